// The stress-controlled plate (dem/walls/servo_plate.hpp + dem/boundaries/stress_servo.hpp): a
// column of pellets in a closed box with frictionless side walls, settled under gravity along -x
// against the wall at x = 0, with the servo plate closing its +x end. Force balance of the whole
// column at rest: the wall at x = 0 carries the column's weight plus what the plate pushes; the
// plate's mean push must be the target (within 3 %), and the difference of the two walls' mean
// forces the weight (within 3 % of the target). A second check: the packing between the walls
// rises as the target rises (the bed behind the plate densifies).
#include <gtest/gtest.h>

#include <cstdio>
#include <memory>

#include "collision_helpers.hpp"
#include "dem/boundaries/stress_servo.hpp"
#include "dem/engine/insertion.hpp"

namespace fz::test {
namespace {

constexpr Real kD = 2 * kRadius;
constexpr Real kHalf = 2.5 * kD;  // box half-width: 5 diameters across, A = (5 d)^2
constexpr Real kLength = 0.08;    // box length [m]
constexpr std::size_t kCount = 280;

struct Column {
  dem::System sys;
  std::unique_ptr<dem::StressServo> servo;
};

// The settled column, then the plate at kLength moving to hold `target` [N].
Column column(Real target) {
  dem::SystemSettings s;
  s.gravity = Vec3(-9.81, 0, 0);
  s.mu = 0.29;
  s.dt = 2e-5;  // t_c(k2) / 10 of a wall contact
  s.skin = 0.3 * kD;
  Column c{dem::System(wb_law(0.5), s), nullptr};
  auto wall = [&](const char* name, Vec3 point, Vec3 normal) {
    c.sys.add_wall({name, dem::Plane{point, normal}, 0.0, {}, {}, {}});  // frictionless walls
  };
  wall("x-", Vec3::Zero(), Vec3::UnitX());
  wall("y-", Vec3(0, -kHalf, 0), Vec3::UnitY());
  wall("y+", Vec3(0, kHalf, 0), -Vec3::UnitY());
  wall("z-", Vec3(0, 0, -kHalf), Vec3::UnitZ());
  wall("z+", Vec3(0, 0, kHalf), -Vec3::UnitZ());
  dem::Random rng(7);
  dem::InsertRequest req;
  req.region = dem::BoxRegion{Vec3(0, -kHalf, -kHalf), Vec3(kLength, kHalf, kHalf)};
  req.count = kCount;
  req.diameter = kD;
  req.density = kDensity;
  EXPECT_EQ(dem::insert_random(c.sys, req, rng).inserted, req.count);
  while (c.sys.time() < 0.2) c.sys.step();  // settle against x = 0
  // The plate half a diameter above the column's top, free to advance onto it.
  Real top = 0;
  for (const auto& x : c.sys.particles().x) top = std::max(top, x.x());
  const Vec3 home(top + 2 * kRadius, 0, 0);
  const std::size_t iplate =
      c.sys.add_wall({"plate", dem::ServoPlate{home, -Vec3::UnitX(), 0.3 * kD}, 0.0, {}, {}, {}});
  dem::StressServoParams sp;
  sp.target_force = target;
  sp.gain = 0.2;  // time constant F_t / (K_b k_p) of 5-20 ms on this column (K_b ~ 500 N/m)
  sp.integral_gain = 20.0;  // k_i / k_p = 100 /s: damping ~0.4-0.7 on this column
  sp.max_speed = 0.1;
  sp.min_travel = -top;  // the plate may advance to the bed
  sp.max_travel = 0;
  sp.ramp_time = 0.02;
  c.servo = std::make_unique<dem::StressServo>(sp, iplate, home, 0.0, c.sys.time());
  return c;
}

struct Held {
  Real plate = 0, bottom = 0, weight = 0, packing = 0, saturated = 0;
};

Real plate_x(const Column& c) {
  return std::get<dem::ServoPlate>(c.sys.walls()[c.servo->wall()].shape).point.x();
}

// Runs the plate to t_end, averaging over its last `window` seconds.
Held hold(Column& c, Real t_end, Real window) {
  Held h;
  int n = 0;
  Real x_plate = 0;
  while (c.sys.time() < t_end) {
    c.servo->before_step(c.sys);
    c.sys.step();
    c.servo->update(c.sys);
    if (c.sys.time() > t_end - window) {
      if (n == 0) c.servo->reset_means();
      h.bottom += -c.sys.walls()[0].reaction_force.x();
      x_plate += plate_x(c);
      ++n;
    }
  }
  h.bottom /= n;
  x_plate /= n;  // mean plate position
  const auto& p = c.sys.particles();
  Real vol = 0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    h.weight += p.mass[i] * 9.81;
    vol += 4.0 / 3.0 * M_PI * std::pow(p.radius[i], 3);
  }
  h.packing = vol / (x_plate * (2 * kHalf) * (2 * kHalf));
  h.plate = c.servo->last().mean_force();
  h.saturated = static_cast<Real>(c.servo->last().saturated_samples) /
                static_cast<Real>(std::max<std::uint64_t>(1, c.servo->last().samples));
  return h;
}

TEST(StressServo, HoldsItsTargetForceAndTheColumnBalancesWeightPlusTarget) {
  const Real target = 0.5;  // N: 2.2 kPa on the 25 d^2 face, ~13x the column's weight
  Column c = column(target);
  const Held h = hold(c, c.sys.time() + 0.15, 0.08);
  std::printf("servo: target %.4f N, plate %.4f N (%.2f %%), bottom - weight %.4f N, weight "
              "%.4f N, packing %.3f, saturated %.1f %% of steps\n",
              target, h.plate, 100 * (h.plate / target - 1), h.bottom - h.weight, h.weight,
              h.packing, 100 * h.saturated);
  EXPECT_NEAR(h.plate, target, 0.03 * target);
  EXPECT_NEAR(h.bottom - h.weight, target, 0.03 * target);  // force balance of the column
  EXPECT_LT(h.saturated, 0.01);  // held by the controller, not by a limit
  EXPECT_EQ(c.sys.particles().size(), kCount);
}

TEST(StressServo, TheBedBehindThePlateDensifiesAsTheTargetRises) {
  Column c = column(0.05);
  Real previous = 0;
  for (const Real target : {0.05, 0.4, 1.5}) {
    c.servo->set_target(target, c.sys.time());
    const Held h = hold(c, c.sys.time() + 0.15, 0.07);
    std::printf("servo: target %.3f N -> packing %.4f (plate %.4f N, bottom - weight %.4f N)\n",
                target, h.packing, h.plate, h.bottom - h.weight);
    EXPECT_NEAR(h.plate, target, 0.05 * target);
    EXPECT_NEAR(h.bottom - h.weight, target, 0.05 * target);
    EXPECT_GT(h.packing, previous + 0.005) << "target " << target << " N";
    previous = h.packing;
  }
}

TEST(StressServo, RefusesBadParametersAndRampsItsTarget) {
  dem::StressServoParams sp;
  sp.target_force = -1;
  EXPECT_THROW(dem::StressServo(sp, 0, Vec3::Zero(), 0, 0), std::invalid_argument);
  sp.target_force = 2;
  sp.ramp_time = 0.1;
  dem::StressServo s(sp, 0, Vec3::Zero(), 0, 1.0);
  EXPECT_DOUBLE_EQ(s.target_at(1.05), 1.0);
  EXPECT_DOUBLE_EQ(s.target_at(1.2), 2.0);
  s.set_target(4, 1.2);
  EXPECT_DOUBLE_EQ(s.target_at(1.25), 3.0);
}

}  // namespace
}  // namespace fz::test
