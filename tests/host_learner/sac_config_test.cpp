#include "mtrf/sac/sac_config.hpp"

#include <fstream>
#include <string>

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

namespace mtrf::sac {
namespace {

using ::testing::HasSubstr;

TEST(SacConfig, DefaultsAreTheReleasedMtrfValues) {
  const auto c = SacConfig::released_mtrf(60, 22);
  EXPECT_EQ(c.hidden, (std::vector<int>{256, 256}));
  EXPECT_EQ(c.batch_size, 256);
  EXPECT_FLOAT_EQ(c.actor_lr, 3e-4f);
  EXPECT_FLOAT_EQ(c.critic_lr, 3e-4f);
  EXPECT_FLOAT_EQ(c.alpha_lr, 3e-4f);
  EXPECT_FLOAT_EQ(c.gamma, 0.99f);
  EXPECT_FLOAT_EQ(c.tau, 5e-3f);
  EXPECT_EQ(c.utd_ratio, 1.0);
  EXPECT_EQ(c.initial_random_steps, 1000);
  EXPECT_EQ(c.replay_capacity, 1'000'000);
  EXPECT_FLOAT_EQ(c.resolved_target_entropy(), -22.0f);
  EXPECT_NO_THROW(c.validate());
}

TEST(SacConfig, PaperPresetUses512UnitsBatch1024AndHalfAMillionReplay) {
  const auto c = SacConfig::paper(60, 22);
  EXPECT_EQ(c.hidden, (std::vector<int>{512, 512}));
  EXPECT_EQ(c.batch_size, 1024);
  EXPECT_EQ(c.replay_capacity, 500'000);
  EXPECT_FLOAT_EQ(c.actor_lr, 3e-4f);
}

TEST(SacConfig, ValidateNamesTheBadField) {
  auto c = SacConfig::released_mtrf(60, 22);
  c.tau = 2.0f;
  try {
    c.validate();
    FAIL() << "tau = 2 accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_THAT(e.what(), HasSubstr("tau"));
    EXPECT_THAT(e.what(), HasSubstr("2"));
  }
}

TEST(SacConfig, YamlPresetAndOverridesApply) {
  const auto node = YAML::Load("{preset: paper, batch_size: 64, utd_ratio: 0.5, hidden: [32, 16]}");
  const auto c = sac_config_from_yaml(node, "inline.yaml", 41, 22);
  EXPECT_EQ(c.batch_size, 64);
  EXPECT_EQ(c.utd_ratio, 0.5);
  EXPECT_EQ(c.hidden, (std::vector<int>{32, 16}));
  EXPECT_EQ(c.replay_capacity, 500'000);  // from the preset
  EXPECT_EQ(c.obs_dim, 41);
}

TEST(SacConfig, YamlUnknownKeyIsRefusedNamingFileAndKey) {
  const auto node = YAML::Load("{batch_sise: 64}");
  try {
    sac_config_from_yaml(node, "task.yaml", 41, 22);
    FAIL() << "typo accepted";
  } catch (const std::runtime_error& e) {
    EXPECT_THAT(e.what(), HasSubstr("task.yaml"));
    EXPECT_THAT(e.what(), HasSubstr("batch_sise"));
  }
}

TEST(SacConfig, YamlBadValueIsRefusedNamingKeyAndValue) {
  try {
    sac_config_from_yaml(YAML::Load("{gamma: fast}"), "task.yaml", 41, 22);
    FAIL() << "non-numeric gamma accepted";
  } catch (const std::runtime_error& e) {
    EXPECT_THAT(e.what(), HasSubstr("gamma"));
    EXPECT_THAT(e.what(), HasSubstr("fast"));
  }
  try {
    sac_config_from_yaml(YAML::Load("{batch_size: -3}"), "task.yaml", 41, 22);
    FAIL() << "negative batch accepted";
  } catch (const std::runtime_error& e) {
    EXPECT_THAT(e.what(), HasSubstr("task.yaml"));
    EXPECT_THAT(e.what(), HasSubstr("batch_size is -3"));
  }
}

TEST(SacConfig, ShippedPaperPresetFileLoads) {
  const std::string path = std::string(MTRF_SOURCE_DIR) + "/host_learner/config/sac_paper.yaml";
  const auto c = load_sac_config(path, 60, 22);
  EXPECT_EQ(c.hidden, (std::vector<int>{512, 512}));
  EXPECT_EQ(c.batch_size, 1024);
}

TEST(SacConfig, MissingFileIsRefusedNamingThePath) {
  try {
    load_sac_config("/nonexistent/sac.yaml", 60, 22);
    FAIL();
  } catch (const std::runtime_error& e) {
    EXPECT_THAT(e.what(), HasSubstr("/nonexistent/sac.yaml"));
  }
}

}  // namespace
}  // namespace mtrf::sac
