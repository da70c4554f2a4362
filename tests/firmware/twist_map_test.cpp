#include "omni/firmware/twist_map.hpp"
#include "omni/core/random.hpp"

#include <random>

#include <gtest/gtest.h>

#include "omni/core/kinematics.hpp"

namespace omni::firmware {
namespace {

template <typename Scalar>
TwistMap<Scalar> from_core(const OmniKinematics& kin) {
  TwistMap<Scalar> map{};
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) {
      map.m[i][j] = static_cast<Scalar>(kin.inverse_matrix()(i, j));
    }
  }
  return map;
}

// The firmware receives core's matrix as nine numbers: both must give the same wheel speeds.
TEST(TwistMapTest, FirmwareAndCoreGiveTheSameWheelSpeeds) {
  OmniGeometry g;
  g.wheel_radii_m = {0.051, 0.0512, 0.0508};
  g.mount_offsets_rad = {0.0, 0.01, -0.005};
  for (const OmniGeometry& geometry : {OmniGeometry{}, g}) {
    const OmniKinematics kin(geometry);
    const TwistMap<double> map_d = from_core<double>(kin);
    const TwistMap<float> map_f = from_core<float>(kin);
    std::mt19937_64 rng(11);
    const auto u = [](std::mt19937_64& draw) { return uniform(draw, -1.5, 1.5); };
    for (int k = 0; k < 1000; ++k) {
      const Twist2 t{u(rng), u(rng), 4.0 * u(rng)};
      const WheelVector expected = kin.wheel_speeds(t);
      double wd[3];
      map_d.apply(t.vx, t.vy, t.omega, wd);
      float wf[3];
      map_f.apply(static_cast<float>(t.vx), static_cast<float>(t.vy),
                  static_cast<float>(t.omega), wf);
      for (int i = 0; i < 3; ++i) {
        EXPECT_NEAR(wd[i], expected(i), 1e-12);
        EXPECT_NEAR(wf[i], expected(i), 1e-4);  // float on the Arduino: ~7 digits of ~100 rad/s
      }
    }
  }
}

}  // namespace
}  // namespace omni::firmware
