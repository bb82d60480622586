#include "mtrf/sac/checkpoint.hpp"

#include <cstring>
#include <filesystem>
#include <fstream>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "mtrf/sac/crc32.hpp"
#include "mtrf/sac/sac_agent.hpp"
#include "mtrf/sac/threads.hpp"
#include "temp_path.hpp"

namespace mtrf::sac {
namespace {

using ::testing::HasSubstr;
constexpr int kObs = 4, kAct = 2, kBatch = 16;

SacConfig small_config(std::vector<int> hidden = {16, 16}) {
  SacConfig c = SacConfig::released_mtrf(kObs, kAct);
  c.hidden = std::move(hidden);
  c.batch_size = kBatch;
  c.seed = 3;
  return c;
}

TransitionBatch random_batch(Rng& rng) {
  TransitionBatch b;
  b.resize(kObs, kAct, kBatch);
  for (auto* m : {&b.obs, &b.next_obs, &b.action}) {
    for (Eigen::Index k = 0; k < m->size(); ++k) (*m)(k) = rng.uniform(-1.0f, 1.0f);
  }
  for (int i = 0; i < kBatch; ++i) b.reward(i) = rng.normal();
  b.done.setZero();
  return b;
}

std::vector<std::uint8_t> read_all(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

void write_all(const std::string& path, const std::vector<std::uint8_t>& bytes) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out.write(reinterpret_cast<const char*>(bytes.data()),
            static_cast<std::streamsize>(bytes.size()));
}

std::string load_error(SacAgent& agent, const std::string& path) {
  try {
    load_agent_file(agent, path);
  } catch (const CheckpointError& e) {
    return e.what();
  }
  return "(loaded without error)";
}

struct CheckpointFixture : ::testing::Test {
  void SetUp() override {
    set_num_threads(1);
    for (int i = 0; i < 7; ++i) trained.update(random_batch(rng));
  }
  Rng rng{5};
  SacAgent trained{small_config()};
  testing::TempPath path{"agent.ckpt"};
};

TEST_F(CheckpointFixture, SavedAndLoadedAgentContinuesBitIdentically) {
  save_agent_file(trained, path.str());
  SacConfig other_seed = small_config();
  other_seed.seed = 999;
  SacAgent restored(other_seed);
  load_agent_file(restored, path.str());
  EXPECT_EQ(restored.actor().params(), trained.actor().params());
  EXPECT_EQ(restored.q2_target().params(), trained.q2_target().params());
  EXPECT_EQ(restored.log_alpha(), trained.log_alpha());
  EXPECT_EQ(restored.updates(), 7);
  EXPECT_EQ(restored.actor_optimizer().t(), 7);
  // Same weights, moments, temperature and RNG: the next updates agree bit for bit.
  Rng batch_rng(77);
  for (int i = 0; i < 3; ++i) {
    const auto b = random_batch(batch_rng);
    const auto s1 = trained.update(b);
    const auto s2 = restored.update(b);
    EXPECT_EQ(s1.critic_loss, s2.critic_loss);
    EXPECT_EQ(s1.actor_loss, s2.actor_loss);
  }
  EXPECT_EQ(restored.actor().params(), trained.actor().params());
  EXPECT_EQ(restored.q1_optimizer().v(), trained.q1_optimizer().v());
}

TEST_F(CheckpointFixture, FileStartsWithMagicAndVersionAndEndsWithItsCrc) {
  save_agent_file(trained, path.str());
  const auto bytes = read_all(path.str());
  ASSERT_GT(bytes.size(), 28u);
  EXPECT_EQ(std::memcmp(bytes.data(), "MTRFSACK", 8), 0);
  std::uint32_t version = 0, stored_crc = 0;
  std::memcpy(&version, bytes.data() + 8, 4);
  std::memcpy(&stored_crc, bytes.data() + bytes.size() - 4, 4);
  EXPECT_EQ(version, CheckpointReader::kVersion);
  EXPECT_EQ(stored_crc, crc32(bytes.data(), bytes.size() - 4));
  EXPECT_FALSE(std::filesystem::exists(path.str() + ".tmp"));
}

TEST_F(CheckpointFixture, TruncatedFileIsRefusedAndTheAgentIsUnchanged) {
  save_agent_file(trained, path.str());
  auto bytes = read_all(path.str());
  SacAgent fresh(small_config());
  const Vector before = fresh.actor().params();
  for (std::size_t keep : {bytes.size() - 1, bytes.size() / 2, std::size_t{10}, std::size_t{0}}) {
    write_all(path.str(), {bytes.begin(), bytes.begin() + static_cast<std::ptrdiff_t>(keep)});
    const auto msg = load_error(fresh, path.str());
    EXPECT_THAT(msg, HasSubstr(path.str())) << keep;
    EXPECT_THAT(msg, HasSubstr("truncated")) << keep;
  }
  EXPECT_EQ(fresh.actor().params(), before);
}

TEST_F(CheckpointFixture, CorruptedByteIsRefusedByTheChecksum) {
  save_agent_file(trained, path.str());
  auto bytes = read_all(path.str());
  bytes[bytes.size() / 2] ^= 0x10;
  write_all(path.str(), bytes);
  SacAgent fresh(small_config());
  const Vector before = fresh.q1().params();
  EXPECT_THAT(load_error(fresh, path.str()), HasSubstr("checksum mismatch"));
  EXPECT_EQ(fresh.q1().params(), before);
}

TEST_F(CheckpointFixture, ForeignFileAndNewerVersionAreRefused) {
  save_agent_file(trained, path.str());
  auto bytes = read_all(path.str());
  auto foreign = bytes;
  std::memcpy(foreign.data(), "PNG\r\n\x1a\n\0", 8);
  write_all(path.str(), foreign);
  SacAgent fresh(small_config());
  EXPECT_THAT(load_error(fresh, path.str()), HasSubstr("bad magic"));

  auto newer = bytes;
  const std::uint32_t v2 = CheckpointReader::kVersion + 1;
  std::memcpy(newer.data() + 8, &v2, 4);
  const std::uint32_t crc = crc32(newer.data(), newer.size() - 4);
  std::memcpy(newer.data() + newer.size() - 4, &crc, 4);
  write_all(path.str(), newer);
  EXPECT_THAT(load_error(fresh, path.str()), HasSubstr("format version 2"));
}

TEST_F(CheckpointFixture, OtherNetworkShapeIsRefusedNamingBothShapes) {
  save_agent_file(trained, path.str());
  SacAgent wider(small_config({32, 32}));
  const auto msg = load_error(wider, path.str());
  EXPECT_THAT(msg, HasSubstr("hidden 16x16"));
  EXPECT_THAT(msg, HasSubstr("hidden 32x32"));
}

TEST_F(CheckpointFixture, MissingFileIsRefusedNamingThePath) {
  SacAgent fresh(small_config());
  EXPECT_THAT(load_error(fresh, path.str() + ".absent"), HasSubstr("cannot open"));
}

TEST(CheckpointRecords, ReaderRefusesMissingAndMistypedRecords) {
  CheckpointWriter w;
  const float f[2] = {1.0f, 2.0f};
  const std::int64_t i[1] = {42};
  w.add_f32("weights", f);
  w.add_i64("steps", i);
  EXPECT_THROW(w.add_f32("weights", f), CheckpointError);
  const auto r = CheckpointReader::from_bytes(w.bytes(), "memory");
  EXPECT_EQ(r.f32("weights", 2)[1], 2.0f);
  EXPECT_EQ(r.i64("steps")[0], 42);
  EXPECT_THROW(r.f32("steps"), CheckpointError);
  EXPECT_THROW(r.f32("weights", 3), CheckpointError);
  EXPECT_THROW(r.u64("absent"), CheckpointError);
}

}  // namespace
}  // namespace mtrf::sac
