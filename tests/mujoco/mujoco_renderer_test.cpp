// MujocoRenderer (include/rendezvous/mujoco/mujoco_renderer.hpp): headless frames of
// the plant's world and the run video.

#include "rendezvous/mujoco/mujoco_renderer.hpp"

#include <cstdio>
#include <filesystem>
#include <string>
#include <vector>

#include <gtest/gtest.h>

namespace rendezvous {
namespace {

MujocoPlant burgers(int n) {
  MujocoPlantSettings s;
  s.model_file = MujocoPlant::default_model_file();
  return MujocoPlant(s, n);
}

TEST(MujocoRenderer, DrawsTheRobotWhereItIs) {
  const MujocoPlant plant = burgers(1);
  const MujocoRenderer renderer(plant, 160, 120);
  auto state = plant.make_state(std::vector<UnicycleState>{UnicycleState::Zero()});
  const std::vector<std::uint8_t> with = renderer.render(*state, Eigen::Vector2d::Zero(), 0.8);
  ASSERT_EQ(with.size(), 160u * 120u * 3u);
  UnicycleState away = UnicycleState::Zero();
  away[0] = 50.0;
  plant.place(*state, 0, away);
  const std::vector<std::uint8_t> without = renderer.render(*state, Eigen::Vector2d::Zero(), 0.8);
  // The centre of the frame: the dark robot, then the light floor.
  const std::size_t centre = (60u * 160u + 80u) * 3u;
  EXPECT_LT(with[centre], 100) << "robot pixel";
  EXPECT_GT(without[centre], 120) << "floor pixel";
}

TEST(MujocoRenderer, RunVideoHasOneFramePerPeriod) {
  const MujocoPlant plant = burgers(2);
  std::vector<double> t;
  std::vector<std::vector<Eigen::Vector3d>> poses;
  for (int k = 0; k <= 20; ++k) {  // 1 s at 20 Hz
    t.push_back(0.05 * k);
    poses.push_back({Eigen::Vector3d(0.1 * k * 0.05, 0, 0), Eigen::Vector3d(1, 0.5, 0.3 * k)});
  }
  const std::string mp4 =
      (std::filesystem::temp_directory_path() / "rendezvous_mujoco_video_test.mp4").string();
  std::filesystem::remove(mp4);
  render_run_video(plant, t, poses, mp4, 10.0, 160, 120);
  ASSERT_TRUE(std::filesystem::exists(mp4));
  // 10 frames per second over [0, 1] s: 11 frames.
  FILE* p = ::popen(("ffprobe -v error -count_frames -select_streams v:0 -show_entries "
                     "stream=nb_read_frames -of csv=p=0 '" +
                     mp4 + "'")
                        .c_str(),
                    "r");
  ASSERT_NE(p, nullptr);
  char buf[64] = "";
  ASSERT_NE(std::fgets(buf, sizeof buf, p), nullptr);
  ::pclose(p);
  EXPECT_EQ(std::stoi(buf), 11);
}

}  // namespace
}  // namespace rendezvous
