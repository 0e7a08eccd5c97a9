// Rigid clumps of overlapping spheres: the union's mass properties against closed forms, the
// torque-free rigid body (energy, angular momentum, the symmetric top's precession), a clump
// coming to rest on a floor at its geometric height, clumps in the screw at 300 rpm (no escapes,
// members never inside a wall), and a bit-identical restart with clumps and rolling resistance.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <numbers>

#include <omp.h>

#include "dem/core/clump_shape.hpp"
#include "dem/core/random.hpp"
#include "dem/engine/insertion.hpp"
#include "dem/observers/escape_guard.hpp"
#include "tests/physics/collision_helpers.hpp"
#include "tests/physics/extruder_helpers.hpp"
#include "tests/physics/same_state.hpp"

namespace fz::test {
namespace {

using std::numbers::pi;

// Two equal spheres (radius r) with centres at x = -a and +a (a < r): the union is a solid of
// revolution whose section radius on x >= 0 is that of the right sphere, rho^2 = r^2 - (x - a)^2
// (t = x - a runs over [-a, r]). Per unit density: V = 2 pi F1, I_axis = pi F2,
// I_perp = 2 pi F3 + (pi / 2) F2 with the antiderivatives below.
struct Dumbbell {
  Real V, axial, transverse;
};
Dumbbell dumbbell(Real r, Real a) {
  auto F1 = [&](Real t) { return r * r * t - t * t * t / 3; };
  auto F2 = [&](Real t) { return std::pow(r, 4) * t - 2 * r * r * std::pow(t, 3) / 3 + std::pow(t, 5) / 5; };
  auto F3 = [&](Real t) {  // of (r^2 - t^2)(t + a)^2
    return r * r * std::pow(t, 3) / 3 + a * r * r * t * t + a * a * r * r * t - std::pow(t, 5) / 5 -
           a * std::pow(t, 4) / 2 - a * a * std::pow(t, 3) / 3;
  };
  const Real f1 = F1(r) - F1(-a), f2 = F2(r) - F2(-a), f3 = F3(r) - F3(-a);
  return {2 * pi * f1, pi * f2, 2 * pi * f3 + 0.5 * pi * f2};
}

TEST(ClumpInertia, OverlappingDumbbellMatchesTheClosedForm) {
  const Real r = 1.0;
  for (Real a : {0.2, 0.5, 0.8}) {
    const std::vector<Vec3> c{Vec3(-a, 0.1, 0.3), Vec3(a, 0.1, 0.3)};
    const Dumbbell d = dumbbell(r, a);
    // Collinear members: the exact path, to rounding.
    const dem::ClumpShape s = dem::make_clump(c, {r, r});
    ASSERT_TRUE(s.exact);
    EXPECT_NEAR(s.volume, d.V, 1e-13 * d.V);
    EXPECT_NEAR(s.inertia[0], d.axial, 1e-13 * d.axial);
    EXPECT_NEAR(s.inertia[1], d.transverse, 1e-13 * d.transverse);
    EXPECT_NEAR(s.inertia[2], d.transverse, 1e-13 * d.transverse);
    // Principal frame: centre of mass at the origin, the members on the first axis.
    EXPECT_NEAR(s.offset[0].x() + s.offset[1].x(), 0, 1e-12);
    EXPECT_NEAR(std::abs(s.offset[0].x()), a, 1e-12);
    EXPECT_NEAR(s.offset[0].tail<2>().norm(), 0, 1e-12);
    // The quadrature (what non-collinear clumps get) on the same body: its rigorous bounds hold,
    // and its midpoint value is within 5e-5 of the exact one with 400 x 400 cells.
    const dem::ClumpShape q = dem::make_clump(c, {r, r}, 400);
    ASSERT_FALSE(q.exact);
    std::printf("dumbbell a = %.1f r: quadrature V %.3e, I %.3e %.3e off (rigorous bounds %.1e, "
                "%.1e)\n",
                a, q.volume / d.V - 1, q.inertia[0] / d.axial - 1, q.inertia[2] / d.transverse - 1,
                q.volume_error / d.V, q.inertia_error / d.axial);
    EXPECT_LE(std::abs(q.volume - d.V), q.volume_error);
    EXPECT_LE(std::abs(q.inertia[0] - d.axial), q.inertia_error);
    EXPECT_LE(std::abs(q.inertia[2] - d.transverse), q.inertia_error);
    EXPECT_NEAR(q.volume, d.V, 5e-5 * d.V);
    EXPECT_NEAR(q.inertia[0], d.axial, 5e-5 * d.axial);
    EXPECT_NEAR(q.inertia[1], d.transverse, 5e-5 * d.transverse);
  }
}

TEST(ClumpInertia, TouchingSpheresGiveTwoSpheresAndTheParallelAxisTheorem) {
  // The non-overlapping limit: no lens, so V = 2 (4/3 pi r^3), I_axis = 2 (8/15 pi r^5), and
  // I_perp = 2 (8/15 pi r^5 + 4/3 pi r^3 r^2).
  const Real r = 0.7, a = r * (1 - 1e-12);
  const dem::ClumpShape s = dem::make_clump({Vec3(0, -a, 0), Vec3(0, a, 0)}, {r, r});
  const Real V = 8.0 / 3 * pi * std::pow(r, 3);
  const Real Ia = 16.0 / 15 * pi * std::pow(r, 5);
  const Real It = Ia + 2 * (4.0 / 3 * pi * std::pow(r, 3)) * r * r;
  EXPECT_NEAR(s.volume, V, 1e-10 * V);
  EXPECT_NEAR(s.inertia[0], Ia, 1e-10 * Ia);
  EXPECT_NEAR(s.inertia[1], It, 1e-10 * It);
  EXPECT_NEAR(s.inertia[2], It, 1e-10 * It);
  // A single sphere: 8/15 pi r^5 about every axis.
  const dem::ClumpShape one = dem::make_clump({Vec3(0.3, 0, 0)}, {r});
  for (int k = 0; k < 3; ++k) EXPECT_NEAR(one.inertia[k], Ia / 2, 1e-13 * Ia);
  // Scaling to a volume: lengths by (V'/V)^(1/3), moments by its fifth power.
  const dem::ClumpShape big = s.scaled_to_volume(8 * s.volume);
  EXPECT_NEAR(big.inertia[2], 32 * s.inertia[2], 1e-12 * big.inertia[2]);
  EXPECT_NEAR(big.radius[0], 2 * r, 1e-12);
  EXPECT_THROW(dem::make_clump({Vec3(0, 0, 0), Vec3(2.1, 0, 0)}, {1, 1}), std::invalid_argument);
}

TEST(ClumpInertia, LentilQuadratureKeepsItsSymmetryAndConverges) {
  // Three equal spheres on a circle: the two in-plane moments are equal, and the plane's normal
  // has the largest; the midpoint value moves by less than 3e-5 when the cells are halved.
  const dem::ClumpShape l = dem::lentil_clump(3, 0.6);
  const dem::ClumpShape fine = dem::make_clump(
      {Vec3(0.6667, 0, 0), Vec3(-0.33333, 0.57735, 0), Vec3(-0.33333, -0.57735, 0)}, {1, 1, 1}, 800);
  ASSERT_FALSE(l.exact);
  EXPECT_NEAR(l.inertia[0], l.inertia[1], 1e-5 * l.inertia[1]);
  EXPECT_GT(l.inertia[2], 1.2 * l.inertia[1]);
  const dem::ClumpShape coarse = dem::make_clump(
      {Vec3(0.6667, 0, 0), Vec3(-0.33333, 0.57735, 0), Vec3(-0.33333, -0.57735, 0)}, {1, 1, 1}, 400);
  std::printf("lentil-like: halving the cells moves V by %.1e, I by %.1e %.1e %.1e\n",
              fine.volume / coarse.volume - 1, fine.inertia[0] / coarse.inertia[0] - 1,
              fine.inertia[1] / coarse.inertia[1] - 1, fine.inertia[2] / coarse.inertia[2] - 1);
  EXPECT_NEAR(fine.volume, coarse.volume, 3e-5 * fine.volume);
  for (int k = 0; k < 3; ++k) EXPECT_NEAR(fine.inertia[k], coarse.inertia[k], 3e-5 * fine.inertia[k]);
  // The rigorous bracket holds the finer value.
  EXPECT_LE(std::abs(fine.volume - coarse.volume), coarse.volume_error);
}

// A clump alone in space (no gravity, no walls): one System, one body.
dem::System free_body(const dem::ClumpShape& shape, const Vec3& omega, Real dt) {
  dem::SystemSettings s;
  s.gravity = Vec3::Zero();
  s.dt = dt;
  s.skin = 0.2 * kRadius;
  dem::System sys(linear_law(0.5), s);
  sys.add_clump(Vec3(0.01, 0.02, 0.03), Vec3(0.1, 0, 0), dem::uniform_rotation(0.3, 0.6, 0.2),
                omega, shape, kDensity);
  return sys;
}

TEST(ClumpRotation, AsymmetricTopKeepsEnergyAndAngularMomentumOverManyPeriods) {
  // Three unequal spheres: three distinct principal moments.
  const dem::ClumpShape shape =
      dem::make_clump({Vec3(0, 0, 0), Vec3(1.2e-3, 0, 0), Vec3(0, 0.9e-3, 0.2e-3)},
                      {1.0e-3, 0.8e-3, 0.7e-3});
  ASSERT_GT(shape.inertia[1] - shape.inertia[0], 0.05 * shape.inertia[1]);
  ASSERT_GT(shape.inertia[2] - shape.inertia[1], 0.05 * shape.inertia[2]);
  const Real dt = 1e-5;
  dem::System sys = free_body(shape, Vec3(60, -25, 40), dt);
  const Vec3 L0 = sys.clumps().L[0];
  const Real E0 = sys.kinetic_energy();
  const Real period = 2 * pi / sys.clumps().omega(0).norm();
  const auto steps = static_cast<std::uint64_t>(60 * period / dt);  // 60 spin periods
  Real err_first = 0, err_last = 0;
  for (std::uint64_t k = 1; k <= steps; ++k) {
    sys.step();
    const Real e = std::abs(sys.kinetic_energy() - E0) / E0;
    if (k <= steps / 10) err_first = std::max(err_first, e);
    if (k > steps - steps / 10) err_last = std::max(err_last, e);
  }
  std::printf("asymmetric top, 60 periods, omega dt = %.1e: max |dE|/E %.2e (first tenth), "
              "%.2e (last tenth), |dL|/|L| %.1e\n",
              sys.clumps().omega(0).norm() * dt, err_first, err_last,
              (sys.clumps().L[0] - L0).norm() / L0.norm());
  // The splitting's energy error is O((omega dt)^2) = 1e-6 here, and bounded: no drift.
  EXPECT_LT(err_first, 1e-5);
  EXPECT_LT(err_last, 1e-5);
  EXPECT_LT(err_last, 2 * err_first + 1e-9);
  EXPECT_LT((sys.clumps().L[0] - L0).norm(), 1e-14 * L0.norm());
  // The body's spin wandered in its own frame (a rigid body's, not a sphere's, motion): the
  // angular velocity is not constant in the lab.
  EXPECT_GT((sys.clumps().omega(0) - Vec3(60, -25, 40)).norm(), 1.0);
  // The members moved with the body: their distances from the centre are the offsets'.
  const auto& p = sys.particles();
  for (std::size_t s = 0; s < shape.size(); ++s)
    EXPECT_NEAR((p.x[s] - sys.clumps().x[0]).norm(), shape.offset[s].norm(), 1e-15);
}

TEST(ClumpRotation, SymmetricTopPrecessesAtTheAnalyticRate) {
  // Two equal spheres on a line: I_a (about the line) < I_t. A torque-free symmetric top's axis
  // turns about L at |L| / I_t (Landau & Lifshitz, Mechanics, section 33).
  const dem::ClumpShape shape =
      dem::cylinder_clump(2, 1.8).scaled_to_volume(4.0 / 3 * pi * std::pow(kRadius, 3));
  const Real dt = 1e-5;
  dem::System sys = free_body(shape, Vec3(0, 0, 0), dt);
  // Spin about the axis plus a transverse part.
  const Eigen::Matrix3d R0 = sys.clumps().q[0].toRotationMatrix();
  const Vec3 omega0 = 80 * R0.col(0) + 30 * R0.col(1);
  dem::System top = free_body(shape, omega0, dt);
  const Vec3 L = top.clumps().L[0];
  const Real It = 0.5 * (top.clumps().inertia[0][1] + top.clumps().inertia[0][2]);
  const Vec3 l = L.normalized();
  const Vec3 u = (Vec3::UnitX() - l * l.x()).normalized(), w = l.cross(u);
  auto angle = [&] {
    const Vec3 e = top.clumps().q[0].toRotationMatrix().col(0);
    return std::atan2(e.dot(w), e.dot(u));
  };
  Real turned = 0, last = angle();
  const std::uint64_t steps = 40000;
  for (std::uint64_t k = 0; k < steps; ++k) {
    top.step();
    const Real a = angle();
    Real d = a - last;
    if (d > pi) d -= 2 * pi;
    if (d < -pi) d += 2 * pi;
    turned += d;
    last = a;
  }
  const Real expect = L.norm() / It * steps * dt;
  std::printf("symmetric top: axis turned %.6f rad about L, analytic %.6f rad\n", turned, expect);
  EXPECT_NEAR(turned, expect, 1e-5 * expect);
  ASSERT_GT(expect, 4 * pi);  // several precession turns
}

TEST(ClumpRest, LentilComesToRestOnAFloorAtItsGeometricHeight) {
  const dem::ClumpShape shape =
      dem::lentil_clump(3, 0.6).scaled_to_volume(4.0 / 3 * pi * std::pow(kRadius, 3));
  dem::SystemSettings s;
  s.dt = 2e-5;
  s.mu = 0.3;
  s.skin = 0.2 * kRadius;
  dem::System sys(linear_law(0.5), s);
  sys.add_wall({"floor", dem::Plane{Vec3::Zero(), Vec3::UnitZ()}, 0.3, {}, {}, {}});
  // Tilted by 40 degrees and spinning, dropped from one pellet size above the floor.
  const dem::Quat q(Eigen::AngleAxis<Real>(0.7, Vec3(1, 0.3, 0).normalized()));
  sys.add_clump(Vec3(0, 0, shape.bounding_radius + 3e-3), Vec3(0.05, 0, 0), q, Vec3(0, 20, 5),
                shape, kDensity);
  Real worst = 0;  // deepest member penetration of the floor, as a fraction of its radius
  for (int k = 0; k < 50000; ++k) {  // 1 s
    sys.step();
    for (std::size_t i = 0; i < sys.particles().size(); ++i)
      worst = std::max(worst, (sys.particles().radius[i] - sys.particles().x[i].z()) /
                                  sys.particles().radius[i]);
  }
  const auto& c = sys.clumps();
  const Real m = c.mass[0], r = shape.radius[0];
  // Lying on its three spheres: the centre at r less the static overlap m g / (3 k).
  const Real expect = r - m * 9.81 / (3 * kStiffness);
  const Vec3 axis = c.q[0].toRotationMatrix().col(2);  // the largest moment: the flat's normal
  std::printf("lentil at rest: z %.6e m (geometric %.6e), |axis.z| %.9f, KE %.2e J, deepest "
              "penetration %.3f r\n",
              c.x[0].z(), expect, std::abs(axis.z()), sys.kinetic_energy(), worst);
  EXPECT_NEAR(c.x[0].z(), expect, 1e-4 * r);
  EXPECT_NEAR(std::abs(axis.z()), 1.0, 1e-6);
  EXPECT_LT(sys.kinetic_energy(), 1e-5 * m * 9.81 * r);  // a residual vibration of ~0.1 mm/s
  EXPECT_LT(worst, 0.05);  // the drop's impact: m v^2 / k, well under a tenth of the radius
}

// Clumps placed at random in the channel of a periodic screw section, clear of the walls.
std::size_t fill_channel_with_clumps(dem::System& sys, const dem::ClumpShape& shape,
                                     std::size_t count, dem::Random& rng, Real x1) {
  using namespace extruder;
  std::size_t placed = 0;
  for (int attempt = 0; attempt < 200000 && placed < count; ++attempt) {
    const Real x = rng.uniform(0, x1), th = rng.uniform(0, 2 * pi);
    const Real rho = std::sqrt(rng.uniform(kRr * kRr, kRb * kRb));
    const Vec3 c(x, rho * std::cos(th), rho * std::sin(th));
    const dem::Quat q = dem::uniform_rotation(rng.uniform(), rng.uniform(), rng.uniform());
    const Eigen::Matrix3d R = q.toRotationMatrix();
    bool ok = true;
    const auto& p = sys.particles();
    for (std::size_t s = 0; s < shape.size() && ok; ++s) {
      const Vec3 m = c + R * shape.offset[s];
      for (const auto& w : sys.walls()) ok = ok && dem::wall_gap(w, m) > shape.radius[s];
      for (std::size_t i = 0; i < p.size() && ok; ++i) {
        Vec3 d = p.x[i] - m;
        d.x() -= x1 * std::round(d.x() / x1);
        ok = d.norm() > p.radius[i] + shape.radius[s];
      }
    }
    if (!ok) continue;
    sys.add_clump(c, Vec3::Zero(), q, Vec3::Zero(), shape, kRho);
    ++placed;
  }
  return placed;
}

TEST(ClumpScrew, LentilsAt300RpmNeverEscapeAndResumeBitForBit) {
  using namespace extruder;
  omp_set_num_threads(1);
  auto make = [] {
    dem::SystemSettings s;
    s.dt = 4e-5;
    s.skin = 0.3 * kR;
    s.period_x0 = 0;
    s.period = kLead;
    s.rolling = dem::RollingEpsd{};
    s.mu_r = 0.1;
    dem::System sys(law("walton_braun"), s);
    add_screw(sys, -kLead, 2 * kLead, rpm_to_omega(300));
    for (auto& w : sys.walls_mut()) w.mu_r = 0.1;
    return sys;
  };
  const dem::ClumpShape shape =
      dem::lentil_clump(3, 0.6).scaled_to_volume(4.0 / 3 * pi * std::pow(kR, 3));
  dem::System sys = make();
  dem::Random rng(11);
  ASSERT_EQ(fill_channel_with_clumps(sys, shape, 300, rng, kLead), 300u);
  dem::EscapeGuard guard({0, 1, 2}, 0.5);
  ASSERT_EQ(guard.check(sys), 0u);
  const Real mass0 = 300 * kRho * shape.volume;

  // One revolution (0.2 s), a restart from the state at 0.1 s beside it.
  const std::uint64_t steps = 5000;
  dem::SystemState saved;
  Real deepest = 0;
  dem::System resumed = make();
  for (std::uint64_t k = 1; k <= steps; ++k) {
    sys.step();
    deepest = std::max(deepest, sys.stats().max_overlap_fraction);
    if (k % 50 == 0) guard.check(sys);
    if (k == steps / 2) {
      saved = sys.save_state();
      resumed.restore_state(saved);
    }
    if (k > steps / 2) resumed.step();
  }
  guard.check(sys);
  std::printf("300 lentils (900 spheres), 1 rev at 300 rpm: %zu escaped, %lld member period "
              "crossings, deepest overlap %.3f d\n",
              guard.count(), static_cast<long long>(sys.ledger().period_crossings), deepest);
  EXPECT_EQ(guard.count(), 0u);
  EXPECT_EQ(sys.clumps().size(), 300u);
  EXPECT_EQ(sys.particles().size(), 900u);
  Real mass = 0;
  for (Real m : sys.particles().mass) mass += m;
  EXPECT_NEAR(mass, mass0, 1e-12 * mass0);
  EXPECT_LT(deepest, 0.2);
  // Conveyed: the members crossed the period end forwards (the screw conveys towards +x).
  EXPECT_GT(sys.ledger().period_crossings, 100);
  ASSERT_GT(saved.contacts.pair_a.size(), 100u);
  expect_same_state(sys, resumed);
  for (std::size_t k = 0; k < sys.clumps().size(); ++k) {
    ASSERT_EQ(sys.clumps().x[k], resumed.clumps().x[k]);
    ASSERT_EQ(sys.clumps().L[k], resumed.clumps().L[k]);
    ASSERT_EQ(sys.clumps().q[k].coeffs(), resumed.clumps().q[k].coeffs());
  }
}

TEST(ClumpInsertion, RandomOrientationsAreUniformAndClear) {
  // insert_random with a clump: whole inside the box, no two members of different clumps
  // overlapping, and the orientations uniform (the mean of the body axis' z^2 is 1/3).
  dem::SystemSettings s;
  dem::System sys(linear_law(0.5), s);
  const dem::ClumpShape shape = dem::cylinder_clump(2, 1.6);
  dem::InsertRequest req;
  req.region = dem::BoxRegion{Vec3(0, 0, 0), Vec3(0.06, 0.06, 0.06)};
  req.count = 600;
  req.diameter = 3e-3;
  req.spread = 0.1;
  req.clump = &shape;
  dem::Random rng(5);
  ASSERT_EQ(dem::insert_random(sys, req, rng).inserted, 600u);
  const auto& p = sys.particles();
  const auto& c = sys.clumps();
  ASSERT_EQ(c.size(), 600u);
  Real z2 = 0;
  for (std::size_t k = 0; k < c.size(); ++k) {
    const Vec3 e = c.q[k].toRotationMatrix().col(0);
    z2 += e.z() * e.z() / c.size();
  }
  // 600 samples of z^2 (variance 4/45): standard error 0.012.
  EXPECT_NEAR(z2, 1.0 / 3, 0.05);
  for (std::size_t i = 0; i < p.size(); ++i) {
    EXPECT_GE(p.x[i].minCoeff() - p.radius[i], -1e-12);
    EXPECT_LE(p.x[i].maxCoeff() + p.radius[i], 0.06 + 1e-12);
    for (std::size_t j = i + 1; j < p.size(); ++j)
      if (i / 2 != j / 2) {
        ASSERT_GE((p.x[i] - p.x[j]).norm(), p.radius[i] + p.radius[j]);
      }
  }
}

}  // namespace
}  // namespace fz::test
