// sim_render turns an LCM log into a film strip and a video, offscreen: a log with a known joint
// motion (written here with lcm::LogFile), rendered under a virtual X server, gives one frame per
// --every seconds, frames that differ from each other (the arm moved), a strip.png and a run.mp4.

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <unistd.h>
#include <vector>

#include <gtest/gtest.h>
#include <lcm/lcm-cpp.hpp>

#include "mtrf/msg/channels.hpp"
#include "mtrf/msg/joint_state.hpp"
#include "mtrf/robot_bindings/bindings.hpp"
#include "mtrf/robot_description/loader.hpp"

namespace mtrf {
namespace {

namespace fs = std::filesystem;

std::vector<char> read(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

TEST(SimRender, RendersAFilmStripAndVideoFromAnLcmLog) {
  if (std::system("command -v xvfb-run >/dev/null 2>&1 && command -v ffmpeg >/dev/null 2>&1") !=
      0) {
    GTEST_SKIP() << "xvfb-run or ffmpeg missing: run scripts/setup";
  }
  const std::string root = MTRF_SOURCE_DIR;
  const robot::Description d = robot::load_description(root + "/config/robots/dhand_sawyer.yaml");
  const fs::path dir = fs::temp_directory_path() / ("mtrf_render_" + std::to_string(getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  const fs::path log_path = dir / "run.lcm";
  {
    lcm::LogFile log(log_path.string(), "w");
    ASSERT_TRUE(log.good());
    joint_state_t s = msg::make_joint_state(robot::to_message_layout(d));
    std::vector<uint8_t> bytes;
    for (int k = 0; k < 40; ++k) {  // 4 s at 10 Hz, the shoulder swinging 1 rad
      for (std::size_t j = 0; j < d.joints.size(); ++j) s.q[j] = d.joints[j].home_rad;
      s.q[0] += 0.025 * k;
      s.seq = k;
      bytes.resize(static_cast<std::size_t>(s.getEncodedSize()));
      s.encode(bytes.data(), 0, static_cast<int>(bytes.size()));
      lcm::LogEvent e{};
      e.eventnum = k;
      e.timestamp = 1'000'000'000 + k * 100'000;
      e.channel = msg::channel(d.id, msg::kChannelState);
      e.datalen = static_cast<int32_t>(bytes.size());
      e.data = bytes.data();
      ASSERT_EQ(log.writeEvent(&e), 0);
    }
  }
  const fs::path out = dir / "render";
  const std::string cmd = std::string("xvfb-run -a ") + MTRF_SIM_RENDER + " --robot " +
                          d.source_path + " --scene " + root + "/models/scenes/valve.xml --log " +
                          log_path.string() + " --out " + out.string() + " --every 1 --mp4 > " +
                          (dir / "render.log").string() + " 2>&1";
  ASSERT_EQ(std::system(cmd.c_str()), 0) << [&] {
    auto l = read(dir / "render.log");
    return std::string(l.begin(), l.end());
  }();
  const auto f0 = read(out / "frame_0000.ppm");
  const auto f3 = read(out / "frame_0003.ppm");
  ASSERT_GT(f0.size(), 100'000U) << "a 640x480 RGB frame";
  EXPECT_EQ(f0.size(), f3.size());
  std::size_t differing = 0;
  for (std::size_t i = 0; i < f0.size(); ++i) differing += f0[i] != f3[i] ? 1 : 0;
  EXPECT_GT(differing, 1000U) << "the arm moved between frame 0 and frame 3";
  EXPECT_FALSE(fs::exists(out / "frame_0004.ppm")) << "one frame per second of a 4 s log";
  EXPECT_GT(fs::file_size(out / "strip.png"), 1000U);
  EXPECT_GT(fs::file_size(out / "run.mp4"), 1000U);
  fs::remove_all(dir);
}

}  // namespace
}  // namespace mtrf
