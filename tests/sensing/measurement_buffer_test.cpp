#include "rendezvous/sensing/measurement_buffer.hpp"

#include <gtest/gtest.h>

#include "rendezvous/error.hpp"

namespace rendezvous {
namespace {

BearingSample at(double t) {
  BearingSample s;
  s.t = t;
  s.valid = true;
  s.g = Eigen::Vector2d(t, 0);
  s.gd = Eigen::Vector2d::Zero();
  return s;
}

TEST(MeasurementBuffer, DelaysByExactlyTheGivenNumberOfSamples) {
  MeasurementBuffer buf(3);
  for (int k = 0; k < 3; ++k) EXPECT_FALSE(buf.push(at(k)).has_value());
  for (int k = 3; k < 20; ++k) {
    const auto out = buf.push(at(k));
    ASSERT_TRUE(out);
    EXPECT_EQ(out->t, k - 3);
    EXPECT_EQ(out->g[0], k - 3);
  }
}

TEST(MeasurementBuffer, ZeroDelayPassesThrough) {
  MeasurementBuffer buf(0);
  EXPECT_EQ(buf.push(at(5))->t, 5);
}

TEST(MeasurementBuffer, LatencyMustBeAWholeNumberOfPeriods) {
  EXPECT_EQ(latency_in_samples(0.2, 0.02), 10);
  EXPECT_EQ(latency_in_samples(0.0, 0.001), 0);
  EXPECT_EQ(latency_in_samples(0.15, 0.001), 150);
  try {
    latency_in_samples(0.0104, 0.001);
    FAIL();
  } catch (const InvalidArgument& e) {
    EXPECT_STREQ(e.what(),
                 "realism.sensing.latency_s: 0.0104 s is not a whole number of sensor periods "
                 "(0.001 s, i.e. 1 / sample_rate_hz or the integrator step); use a multiple "
                 "such as 0.01 s");
  }
  try {
    latency_in_samples(-0.1, 0.001);
    FAIL();
  } catch (const InvalidArgument& e) {
    EXPECT_STREQ(e.what(), "realism.sensing.latency_s: must be >= 0, got -0.1");
  }
  EXPECT_THROW(MeasurementBuffer(-1), InvalidArgument);
}

}  // namespace
}  // namespace rendezvous
