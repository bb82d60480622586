// sim_render: offscreen film strips and videos of a run, afterwards, from its LCM log
// (docs/design.md §8). Replays <robot>/STATE (joint positions) and <robot>/MOCAP (object pose) into
// the scene, renders from the scene's camera `scene_camera` with MuJoCo's OpenGL renderer
// (GLFW, an invisible window; on a headless machine run it under xvfb-run), and writes
//   <out>/frame_NNNN.ppm   one frame every --every seconds of the log
//   <out>/strip.png        the frames tiled in a row (ffmpeg)
//   <out>/run.mp4          the frames as a video (ffmpeg), with --mp4
//
//   xvfb-run -a sim_render --robot config/robots/dhand_sawyer.yaml
//       --scene models/scenes/valve.xml --log runs/r1/lcm.log.00 --out runs/r1/render

#include <GLFW/glfw3.h>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>
#include <lcm/lcm-cpp.hpp>
#include <mujoco/mujoco.h>

#include "mtrf/msg/channels.hpp"
#include "mtrf/msg/receive.hpp"
#include "mtrf/robot_bindings/bindings.hpp"
#include "mtrf/robot_description/loader.hpp"
#include "mtrf/sim_bridge/simulation.hpp"

namespace {

namespace fs = std::filesystem;

void write_ppm(const std::string& path, const std::vector<unsigned char>& rgb, int w, int h) {
  std::ofstream out(path, std::ios::binary);
  out << "P6\n" << w << " " << h << "\n255\n";
  for (int y = h - 1; y >= 0; --y) {  // OpenGL rows are bottom-up
    out.write(reinterpret_cast<const char*>(rgb.data() + static_cast<std::size_t>(y) *
                                                             static_cast<std::size_t>(w) * 3),
              static_cast<std::streamsize>(w) * 3);
  }
}

int run(int argc, char** argv) {
  CLI::App app{"sim_render: film strips and videos of a run from its LCM log"};
  std::string robot_path, scene_path, log_path, out_dir;
  double every_s = 1.0;
  int max_frames = 12;
  bool mp4 = false;
  app.add_option("--robot", robot_path, "robot description YAML")
      ->required()
      ->check(CLI::ExistingFile);
  app.add_option("--scene", scene_path, "MJCF scene")->required()->check(CLI::ExistingFile);
  app.add_option("--log", log_path, "LCM log of the run (lcm-logger)")
      ->required()
      ->check(CLI::ExistingFile);
  app.add_option("--out", out_dir, "output folder")->required();
  app.add_option("--every", every_s, "seconds of log between frames");
  app.add_option("--max-frames", max_frames, "frames in the strip at most");
  app.add_flag("--mp4", mp4, "also write run.mp4");
  CLI11_PARSE(app, argc, argv);

  const mtrf::robot::Description d = mtrf::robot::load_description(robot_path);
  const mtrf::msg::Layout layout = mtrf::robot::to_message_layout(d);
  mtrf::sim::Simulation sim(scene_path, d);
  const mjModel* m = sim.model();
  mjData* data = sim.data();
  const int camera = mj_name2id(m, mjOBJ_CAMERA, "scene_camera");
  const int object = mj_name2id(m, mjOBJ_BODY, "object");
  const int object_qpos =
      object >= 0 && m->body_jntnum[object] > 0 ? m->jnt_qposadr[m->body_jntadr[object]] : -1;

  if (glfwInit() != GLFW_TRUE)
    throw std::runtime_error("cannot initialise GLFW (no display? run under xvfb-run -a)");
  glfwWindowHint(GLFW_VISIBLE, GLFW_FALSE);
  GLFWwindow* window = glfwCreateWindow(64, 64, "sim_render", nullptr, nullptr);
  if (window == nullptr)
    throw std::runtime_error("cannot create an OpenGL context (no display? run under xvfb-run -a)");
  glfwMakeContextCurrent(window);
  mjvCamera cam;
  mjvOption opt;
  mjvScene scn;
  mjrContext con;
  mjv_defaultCamera(&cam);
  mjv_defaultOption(&opt);
  mjv_defaultScene(&scn);
  mjr_defaultContext(&con);
  mjv_makeScene(m, &scn, 4000);
  mjr_makeContext(m, &con, mjFONTSCALE_100);
  mjr_setBuffer(mjFB_OFFSCREEN, &con);
  if (camera >= 0) {
    cam.type = mjCAMERA_FIXED;
    cam.fixedcamid = camera;
  }
  const mjrRect viewport = {0, 0, con.offWidth, con.offHeight};
  std::vector<unsigned char> rgb(static_cast<std::size_t>(viewport.width) *
                                 static_cast<std::size_t>(viewport.height) * 3);

  fs::create_directories(out_dir);
  lcm::LogFile log(log_path, "r");
  if (!log.good()) throw std::runtime_error(log_path + ": cannot read the LCM log");
  const std::string state_channel = mtrf::msg::channel(d.id, mtrf::msg::kChannelState);
  const std::string mocap_channel = mtrf::msg::channel(d.id, mtrf::msg::kChannelMocap);
  int64_t first_us = -1, next_us = 0;
  int frames = 0;
  bool have_state = false;
  for (const lcm::LogEvent* e = log.readNextEvent(); e != nullptr && frames < max_frames;
       e = log.readNextEvent()) {
    if (e->channel == state_channel) {
      mtrf::joint_state_t s;
      if (!mtrf::msg::decode_and_validate(e->data, static_cast<std::size_t>(e->datalen), layout, s))
        continue;
      for (std::size_t j = 0; j < d.joints.size(); ++j) {
        data->qpos[m->jnt_qposadr[mj_name2id(m, mjOBJ_JOINT, d.joints[j].name.c_str())]] = s.q[j];
      }
      have_state = true;
    } else if (e->channel == mocap_channel && object_qpos >= 0) {
      mtrf::mocap_t mo;
      if (!mtrf::msg::decode_and_validate(e->data, static_cast<std::size_t>(e->datalen), layout,
                                          mo) ||
          mo.valid == 0)
        continue;
      for (int i = 0; i < 3; ++i) data->qpos[object_qpos + i] = mo.pos[i];
      for (int i = 0; i < 4; ++i) data->qpos[object_qpos + 3 + i] = mo.quat[i];
    } else {
      continue;
    }
    if (first_us < 0) first_us = e->timestamp;
    if (!have_state || e->timestamp - first_us < next_us) continue;
    next_us += static_cast<int64_t>(every_s * 1e6);
    mj_forward(m, data);
    mjv_updateScene(m, data, &opt, nullptr, &cam, mjCAT_ALL, &scn);
    mjr_render(viewport, &scn, &con);
    mjr_readPixels(rgb.data(), nullptr, viewport, &con);
    char name[64];
    std::snprintf(name, sizeof(name), "frame_%04d.ppm", frames++);
    write_ppm((fs::path(out_dir) / name).string(), rgb, viewport.width, viewport.height);
  }
  mjr_freeContext(&con);
  mjv_freeScene(&scn);
  glfwDestroyWindow(window);
  glfwTerminate();
  if (frames == 0)
    throw std::runtime_error(log_path + ": no " + state_channel + " messages to render");

  const std::string frames_glob = (fs::path(out_dir) / "frame_%04d.ppm").string();
  const std::string strip = (fs::path(out_dir) / "strip.png").string();
  const std::string tile = "tile=" + std::to_string(frames) + "x1";
  const std::string strip_cmd = "ffmpeg -loglevel error -y -i '" + frames_glob +
                                "' -vf 'scale=320:-1," + tile + "' -frames:v 1 '" + strip + "'";
  if (std::system(strip_cmd.c_str()) != 0)
    throw std::runtime_error("ffmpeg failed to write " + strip);
  if (mp4) {
    const std::string video = (fs::path(out_dir) / "run.mp4").string();
    const std::string mp4_cmd = "ffmpeg -loglevel error -y -framerate 4 -i '" + frames_glob +
                                "' -pix_fmt yuv420p '" + video + "'";
    if (std::system(mp4_cmd.c_str()) != 0)
      throw std::runtime_error("ffmpeg failed to write " + video);
  }
  std::printf("sim_render: %d frames, %s\n", frames, strip.c_str());
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  try {
    return run(argc, argv);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "sim_render: %s\n", e.what());
    return 1;
  }
}
