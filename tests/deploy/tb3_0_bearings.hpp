#pragma once

// A bearing message for tb3_0 of deploy/config/experiment2.yaml, as the bearing
// service sends it: its three neighbours, each valid and active at bearing g, its own
// pose valid. Shared by the DDS fault tests and the fuzz seeds (fuzz/dds_seeds.cpp).

#include <array>

#include "rendezvous_msgs.h"

inline rendezvous_msgs::msg::BearingMeasurements tb3_0_bearings(const std::array<double, 2>& g) {
  rendezvous_msgs::msg::BearingMeasurements b;
  b.robot("tb3_0");
  b.pose_valid(true);
  b.neighbours().resize(3);
  const char* names[] = {"tb3_1", "tb3_3", "tb3_5"};
  for (int k = 0; k < 3; ++k) {
    b.neighbours()[k].neighbour(names[k]);
    b.neighbours()[k].valid(true);
    b.neighbours()[k].active(true);
    b.neighbours()[k].g(g);
  }
  return b;
}
