#include "rendezvous/mujoco/mujoco_renderer.hpp"

#include <EGL/egl.h>
#include <mujoco/mujoco.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>

#include "mujoco_state.hpp"
#include "rendezvous/error.hpp"

namespace rendezvous {

using namespace mujoco_detail;  // src/mujoco/mujoco_state.hpp

struct MujocoRenderer::Impl {
  EGLDisplay display = EGL_NO_DISPLAY;
  EGLContext context = EGL_NO_CONTEXT;
  ModelPtr model;
  mjvScene scene;
  mjvOption option;
  mutable mjrContext gl;
  bool made = false;
};

namespace {

/// The surfaceless platform of Mesa (EGL_MESA_platform_surfaceless), else the default.
EGLDisplay headless_display() {
  using GetPlatformDisplay = EGLDisplay (*)(EGLenum, void*, const EGLint*);
  constexpr EGLenum kSurfaceless = 0x31DD;  // EGL_PLATFORM_SURFACELESS_MESA
  const auto get = reinterpret_cast<GetPlatformDisplay>(eglGetProcAddress("eglGetPlatformDisplayEXT"));
  if (get) {
    EGLDisplay d = get(kSurfaceless, EGL_DEFAULT_DISPLAY, nullptr);
    if (d != EGL_NO_DISPLAY) return d;
  }
  return eglGetDisplay(EGL_DEFAULT_DISPLAY);
}

[[noreturn]] void egl_fail(const char* step) {
  char code[16];
  std::snprintf(code, sizeof code, "0x%x", static_cast<unsigned>(eglGetError()));
  throw InvalidArgument(std::string("MuJoCo rendering: ") + step + " failed (EGL error " + code +
                        "); offscreen rendering needs Mesa's EGL (libegl1, libgl1-mesa-dri)");
}

}  // namespace

MujocoRenderer::MujocoRenderer(const MujocoPlant& plant, int width, int height)
    : plant_(plant), width_(width), height_(height), impl_(std::make_unique<Impl>()) {
  require(width > 0 && height > 0, "MuJoCo rendering: frame size must be positive, got ", width, " x ",
          height);
  Impl& r = *impl_;
  r.display = headless_display();
  EGLint major = 0, minor = 0;
  if (r.display == EGL_NO_DISPLAY || !eglInitialize(r.display, &major, &minor))
    egl_fail("eglInitialize");
  const EGLint attributes[] = {EGL_RED_SIZE,
                               8,
                               EGL_GREEN_SIZE,
                               8,
                               EGL_BLUE_SIZE,
                               8,
                               EGL_ALPHA_SIZE,
                               8,
                               EGL_DEPTH_SIZE,
                               24,
                               EGL_STENCIL_SIZE,
                               8,
                               EGL_COLOR_BUFFER_TYPE,
                               EGL_RGB_BUFFER,
                               EGL_SURFACE_TYPE,
                               EGL_PBUFFER_BIT,
                               EGL_RENDERABLE_TYPE,
                               EGL_OPENGL_BIT,
                               EGL_NONE};
  EGLConfig config;
  EGLint count = 0;
  if (!eglChooseConfig(r.display, attributes, &config, 1, &count) || count < 1)
    egl_fail("eglChooseConfig");
  if (!eglBindAPI(EGL_OPENGL_API)) egl_fail("eglBindAPI");
  r.context = eglCreateContext(r.display, config, EGL_NO_CONTEXT, nullptr);
  if (r.context == EGL_NO_CONTEXT) egl_fail("eglCreateContext");
  if (!eglMakeCurrent(r.display, EGL_NO_SURFACE, EGL_NO_SURFACE, r.context)) egl_fail("eglMakeCurrent");
  // The renderer's own copy of the team model: its offscreen buffer must hold the frame.
  r.model.reset(mj_copyModel(nullptr, plant.impl_->model.get()));
  mjModel* m = r.model.get();
  m->vis.global.offwidth = std::max(m->vis.global.offwidth, width);
  m->vis.global.offheight = std::max(m->vis.global.offheight, height);
  mjv_defaultScene(&r.scene);
  mjv_defaultOption(&r.option);
  mjr_defaultContext(&r.gl);
  mjv_makeScene(m, &r.scene, 4000);
  mjr_makeContext(m, &r.gl, mjFONTSCALE_100);
  mjr_setBuffer(mjFB_OFFSCREEN, &r.gl);
  r.made = true;
}

MujocoRenderer::~MujocoRenderer() {
  Impl& r = *impl_;
  if (r.made) {
    mjr_freeContext(&r.gl);
    mjv_freeScene(&r.scene);
  }
  if (r.context != EGL_NO_CONTEXT) {
    eglMakeCurrent(r.display, EGL_NO_SURFACE, EGL_NO_SURFACE, EGL_NO_CONTEXT);
    eglDestroyContext(r.display, r.context);
  }
  if (r.display != EGL_NO_DISPLAY) eglTerminate(r.display);
}

std::vector<std::uint8_t> MujocoRenderer::render(const PlantState& state, const Eigen::Vector2d& lookat,
                                                 double distance) const {
  const MujocoState& s = as_state(state);
  mjvCamera camera;
  mjv_defaultCamera(&camera);
  camera.type = mjCAMERA_FREE;
  camera.lookat[0] = lookat[0];
  camera.lookat[1] = lookat[1];
  camera.lookat[2] = 0.05;
  camera.distance = distance;
  camera.elevation = -35.0;
  camera.azimuth = 90.0;
  mjv_updateScene(s.model.get(), s.data.get(), &impl_->option, nullptr, &camera, mjCAT_ALL,
                  &impl_->scene);
  const mjrRect viewport{0, 0, width_, height_};
  mjr_render(viewport, &impl_->scene, &impl_->gl);
  std::vector<std::uint8_t> bottom_up(static_cast<std::size_t>(width_) * height_ * 3);
  mjr_readPixels(bottom_up.data(), nullptr, viewport, &impl_->gl);
  std::vector<std::uint8_t> rgb(bottom_up.size());
  const std::size_t row = static_cast<std::size_t>(width_) * 3;
  for (int y = 0; y < height_; ++y)
    std::copy_n(bottom_up.data() + static_cast<std::size_t>(height_ - 1 - y) * row, row,
                rgb.data() + static_cast<std::size_t>(y) * row);
  return rgb;
}

void render_run_video(const MujocoPlant& plant, std::span<const double> times,
                      std::span<const std::vector<Eigen::Vector3d>> poses, const std::string& mp4,
                      double fps, int width, int height) {
  require(!times.empty() && times.size() == poses.size(),
          "MuJoCo rendering: expected one pose set "
          "per sample time, got ",
          poses.size(), " for ", times.size());
  require(fps > 0.0, "MuJoCo rendering: fps must be > 0, got ", fps);
  const MujocoRenderer renderer(plant, width, height);
  const int n = plant.num_robots();
  std::vector<UnicycleState> at_rest(n, UnicycleState::Zero());
  auto state = plant.make_state(at_rest);
  // The camera frames the whole run once: centroid of every pose, the largest spread.
  Eigen::Vector2d lo = Eigen::Vector2d::Constant(1e300), hi = -lo;
  for (const auto& frame : poses)
    for (const Eigen::Vector3d& p : frame) {
      lo = lo.cwiseMin(p.head<2>());
      hi = hi.cwiseMax(p.head<2>());
    }
  const Eigen::Vector2d centre = 0.5 * (lo + hi);
  const double distance = std::max(1.0, 1.3 * (hi - lo).maxCoeff() + 0.5);
  const std::string cmd = "ffmpeg -y -loglevel error -f rawvideo -pix_fmt rgb24 -s " +
                          std::to_string(width) + "x" + std::to_string(height) + " -r " +
                          std::to_string(fps) + " -i - -pix_fmt yuv420p -c:v libx264 '" + mp4 + "'";
  FILE* pipe = ::popen(cmd.c_str(), "w");
  require(pipe != nullptr, "MuJoCo rendering: cannot start ffmpeg");
  std::size_t k = 0;
  bool ok = true;
  for (double t = times.front(); t <= times.back() + 1e-9 && ok; t += 1.0 / fps) {
    while (k + 1 < times.size() && times[k + 1] <= t + 1e-9) ++k;
    for (int i = 0; i < n; ++i) {
      UnicycleState x = UnicycleState::Zero();
      x.head<3>() = poses[k][static_cast<std::size_t>(i)];
      plant.place(*state, i, x);
    }
    const std::vector<std::uint8_t> frame = renderer.render(*state, centre, distance);
    ok = std::fwrite(frame.data(), 1, frame.size(), pipe) == frame.size();
  }
  const int status = ::pclose(pipe);
  require(ok && status == 0, "MuJoCo rendering: ffmpeg failed writing ", mp4, " (exit status ", status,
          ")");
}

void render_run_video(const MujocoPlant& plant, const RunResult& run, const std::string& mp4) {
  std::vector<double> times;
  std::vector<std::vector<Eigen::Vector3d>> poses;
  for (const TeamSample& sample : run.samples) {
    times.push_back(sample.t);
    std::vector<Eigen::Vector3d> frame;
    for (const RobotSample& r : sample.robots) frame.emplace_back(r.x.head<3>());
    poses.push_back(std::move(frame));
  }
  render_run_video(plant, times, poses, mp4);
}

}  // namespace rendezvous
