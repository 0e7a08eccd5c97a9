// ns per HelicalFlight::closest() call, exact vs the seed's tangent-plane approximation, and the
// cheap reject, for pellet centres near the flight (Table 2 geometry, 3 mm pellets).
#include <chrono>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <random>
#include <vector>

#include "dem/walls/helical_flight.hpp"

using namespace fz::dem;

int main() {
  HelicalFlightParams prm;
  prm.barrel_radius = 0.0254;
  prm.root_radius = 0.0254 - 0.01016;
  prm.lead = 0.0508;
  prm.thickness = 0.00508;
  prm.x0 = 0;
  prm.x1 = 6 * prm.lead;
  const HelicalFlight f(prm);
  const Real pi = std::numbers::pi_v<Real>, b = f.helix_b(), a = f.axial_thickness();
  std::mt19937_64 rng(1);
  std::uniform_real_distribution<Real> U(0, 1);
  // Centres within a pellet radius of a flank (the contact case) and anywhere in the channel.
  std::vector<Vec3> near, any;
  for (int i = 0; i < 4096; ++i) {
    const Real th = 2 * pi * U(rng), r = prm.root_radius + (prm.barrel_radius - prm.root_radius) * U(rng);
    const int side = i % 2 ? 1 : -1;
    const Real x = prm.x0 + b * th + side * (a / 2 + 1.5e-3 * U(rng) / std::cos(f.helix_angle(r))) +
                   prm.lead * (1 + i % 4);
    near.emplace_back(x, r * std::cos(th), r * std::sin(th));
    const Real xa = prm.x0 + (prm.x1 - prm.x0) * U(rng);
    any.emplace_back(xa, r * std::cos(th), r * std::sin(th));
  }
  auto time = [](const char* what, auto&& fn, const std::vector<Vec3>& pts) {
    volatile Real sink = 0;
    const int reps = 200;
    const auto t0 = std::chrono::steady_clock::now();
    for (int k = 0; k < reps; ++k)
      for (const Vec3& p : pts) sink = sink + fn(p);
    const auto t1 = std::chrono::steady_clock::now();
    const double ns = std::chrono::duration<double, std::nano>(t1 - t0).count() / (reps * pts.size());
    std::printf("%-44s %8.1f ns/call\n", what, ns);
  };
  time("exact closest, centre near a flank", [&](const Vec3& p) { return f.closest_exact(p).gap; }, near);
  time("seed approximate, centre near a flank", [&](const Vec3& p) { return f.closest_seed_approximate(p).gap; }, near);
  time("exact closest, anywhere in the channel", [&](const Vec3& p) { return f.closest_exact(p).gap; }, any);
  time("seed approximate, anywhere in the channel", [&](const Vec3& p) { return f.closest_seed_approximate(p).gap; }, any);
  time("maybe_within(1.5 mm), anywhere in the channel", [&](const Vec3& p) { return Real(f.maybe_within(p, 1.5e-3)); }, any);
  return 0;
}
