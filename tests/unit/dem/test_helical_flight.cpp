// HelicalFlight: exact closest point against an independent brute force (grid over every surface
// piece, then nested golden-section refinement of the best seeds), the seed's tangent-plane
// approximation against its derived error bound, and the cheap reject never rejecting a contact.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <random>
#include <vector>

#include "brute_force.hpp"
#include "dem/core/random.hpp"
#include "dem/walls/helical_flight.hpp"

using fz::dem::FlightDistance;
using fz::dem::FlightThickness;
using fz::dem::HelicalFlight;
using fz::dem::HelicalFlightParams;
using fz::dem::Real;
using fz::dem::Vec3;

namespace {
constexpr Real kPi = std::numbers::pi_v<Real>;
constexpr Real kPellet = 3e-3;            // pellet diameter [m]
constexpr Real kTol = 1e-6 * kPellet;     // required distance accuracy

// Table 2 of the seed: D_b 50.8 mm, H 10.16 mm, L 50.8 mm, e 5.08 mm (normal), three turns.
HelicalFlightParams table2(int starts = 1) {
  HelicalFlightParams p;
  p.barrel_radius = 0.0254;
  p.root_radius = 0.0254 - 0.01016;
  p.lead = 0.0508;
  p.thickness = 0.00508;
  p.thickness_kind = FlightThickness::Normal;
  p.starts = starts;
  p.start_angle = 0.3;
  p.x0 = 0.0;
  p.x1 = 3 * 0.0508;
  return p;
}

Vec3 cyl(Real x, Real r, Real th) { return Vec3(x, r * std::cos(th), r * std::sin(th)); }

using fz::test::golden;

// The flight's surface as parametrised pieces S(u, v), u ∈ [u0, u1], v ∈ [0, 1] → point.
// Independent of the implementation: built from the definition in helical_flight.hpp.
struct Brute {
  HelicalFlightParams prm;
  Real a, b, P;
  struct Piece {
    int kind;  // 0 pushing flank, 1 trailing flank, 2 crest, 3 cap x0, 4 cap x1
    Real centre;  // axial offset of the band centre for this start at θ = θ0 (j L/n)
    Real u0, u1;  // θ range
  };
  std::vector<Piece> pieces;

  explicit Brute(const HelicalFlight& f) : prm(f.params()), a(f.axial_thickness()), b(f.helix_b()) {
    P = prm.lead / prm.starts;
    for (int j = 0; j < prm.starts; ++j) {
      const Real c = -j * P;  // centre x_c(θ) = x0 + b(θ − θ0) + c
      // θ where x_c ± a/2 spans [x0, x1]
      auto th = [&](Real x, Real off) { return prm.start_angle + (x - prm.x0 - c - off) / b; };
      pieces.push_back({0, c, th(prm.x0, a / 2), th(prm.x1, a / 2)});
      pieces.push_back({1, c, th(prm.x0, -a / 2), th(prm.x1, -a / 2)});
      pieces.push_back({2, c, th(prm.x0, a / 2), th(prm.x1, -a / 2)});
      pieces.push_back({3, c, th(prm.x0, a / 2), th(prm.x0, -a / 2)});
      pieces.push_back({4, c, th(prm.x1, a / 2), th(prm.x1, -a / 2)});
    }
  }
  Real xc(const Piece& pc, Real th) const { return prm.x0 + b * (th - prm.start_angle) + pc.centre; }
  // Point of piece at (θ, v ∈ [0, 1]).
  Vec3 at(const Piece& pc, Real th, Real v) const {
    const Real Rr = prm.root_radius, Rb = prm.barrel_radius;
    switch (pc.kind) {
      case 0: return cyl(xc(pc, th) + a / 2, Rr + v * (Rb - Rr), th);
      case 1: return cyl(xc(pc, th) - a / 2, Rr + v * (Rb - Rr), th);
      case 2: {  // crest: x over the band's extent at θ, clipped to [x0, x1]
        const Real lo = std::max(prm.x0, xc(pc, th) - a / 2);
        const Real hi = std::min(prm.x1, xc(pc, th) + a / 2);
        return cyl(lo + v * std::max<Real>(0, hi - lo), Rb, th);
      }
      case 3: return cyl(prm.x0, Rr + v * (Rb - Rr), th);
      default: return cyl(prm.x1, Rr + v * (Rb - Rr), th);
    }
  }
  struct Result { Real d; Vec3 q; Real second; };
  Result nearest(const Vec3& p) const {
    struct Seed { Real d2; int piece; Real th, v; };
    std::vector<Seed> seeds;
    Real grid_best = 1e300;
    const int nv = 12;
    for (int k = 0; k < static_cast<int>(pieces.size()); ++k) {
      const Piece& pc = pieces[k];
      const int nth = std::max(8, static_cast<int>(std::abs(pc.u1 - pc.u0) / (2 * kPi) * 240));
      Seed s1{1e300, k, 0, 0}, s2{1e300, k, 0, 0};
      for (int i = 0; i <= nth; ++i) {
        const Real th = pc.u0 + (pc.u1 - pc.u0) * i / nth;
        for (int m = 0; m <= nv; ++m) {
          const Real v = Real(m) / nv;
          const Real d2 = (p - at(pc, th, v)).squaredNorm();
          if (d2 < s1.d2) {
            if (std::abs(th - s1.th) > 0.4) s2 = s1;
            s1 = {d2, k, th, v};
          } else if (d2 < s2.d2 && std::abs(th - s1.th) > 0.4) {
            s2 = {d2, k, th, v};
          }
        }
      }
      grid_best = std::min(grid_best, s1.d2);
      seeds.push_back(s1);
      if (s2.d2 < 1e299) seeds.push_back(s2);
    }
    const Real slack = 2.0e-3;  // > grid cell diagonal
    const Real gb = std::sqrt(grid_best);
    Result res{1e300, Vec3::Zero(), 1e300};
    std::vector<std::pair<Real, int>> per_piece;
    for (const Seed& s : seeds) {
      if (std::sqrt(s.d2) > gb + slack) continue;
      const Piece& pc = pieces[s.piece];
      const int nth = std::max(8, static_cast<int>(std::abs(pc.u1 - pc.u0) / (2 * kPi) * 240));
      const Real dth = 1.5 * std::abs(pc.u1 - pc.u0) / nth;
      const Real tlo = std::max(std::min(pc.u0, pc.u1), s.th - dth);
      const Real thi = std::min(std::max(pc.u0, pc.u1), s.th + dth);
      Real vbest = 0;
      auto inner = [&](Real th) {
        Real va;
        const Real d = golden([&](Real v) { return (p - at(pc, th, v)).norm(); }, 0, 1, 48, &va);
        vbest = va;
        return d;
      };
      Real th_best;
      const Real d = golden(inner, tlo, thi, 48, &th_best);
      inner(th_best);
      const Vec3 q = at(pc, th_best, vbest);
      per_piece.push_back({d, s.piece});
      if (d < res.d) {
        res.d = d;
        res.q = q;
      }
    }
    for (auto& [d, k] : per_piece)
      if (d > res.d + 1e-9) res.second = std::min(res.second, d);
    return res;
  }
};

struct Sampler {
  std::mt19937_64 rng{12345};
  Real uni(Real lo, Real hi) { return std::uniform_real_distribution<Real>(lo, hi)(rng); }
};

// Point sets of the brief: channel, near flanks, near edges, under the hopper, near the axis,
// inside the band, near the ends.
std::vector<Vec3> test_points(const HelicalFlight& f, int per_set) {
  const auto& p = f.params();
  const Real Rr = p.root_radius, Rb = p.barrel_radius, a = f.axial_thickness(), b = f.helix_b();
  Sampler s;
  std::vector<Vec3> pts;
  auto flank_x = [&](Real th, int side, int turn) {
    return p.x0 + b * (th - p.start_angle) + side * a / 2 + turn * p.lead;
  };
  for (int i = 0; i < per_set; ++i)  // channel
    pts.push_back(cyl(s.uni(p.x0 + 0.02, p.x1 - 0.02), s.uni(Rr, Rb), s.uni(-kPi, kPi)));
  for (int i = 0; i < per_set; ++i) {  // near flanks, both sides, offset along the normal
    const Real th = s.uni(-kPi, kPi), r = s.uni(Rr, Rb);
    const int side = i % 2 ? 1 : -1;
    const Vec3 q = cyl(flank_x(th, side, 1), r, th);
    const Vec3 n = Vec3(r, b * std::sin(th), -b * std::cos(th)).normalized() * side;
    pts.push_back(q + s.uni(-2e-3, 2e-3) * n);
  }
  for (int i = 0; i < per_set; ++i) {  // near crest and root edges
    const Real th = s.uni(-kPi, kPi);
    const int side = i % 2 ? 1 : -1;
    const Real r = (i / 2) % 2 ? Rb : Rr;
    pts.push_back(cyl(flank_x(th, side, 1), r, th) +
                  Vec3(s.uni(-2e-3, 2e-3), s.uni(-2e-3, 2e-3), s.uni(-2e-3, 2e-3)));
  }
  for (int i = 0; i < per_set; ++i)  // under the hopper (above the crest)
    pts.push_back(cyl(s.uni(p.x0 + 0.01, p.x1 - 0.01), s.uni(Rb, Rb + 0.01), s.uni(-kPi, kPi)));
  for (int i = 0; i < per_set / 2; ++i)  // near the axis
    pts.push_back(cyl(s.uni(p.x0 + 0.01, p.x1 - 0.01), s.uni(0, 3e-3), s.uni(-kPi, kPi)));
  for (int i = 0; i < per_set; ++i) {  // inside the band
    const Real th = s.uni(-kPi, kPi);
    pts.push_back(cyl(flank_x(th, 0, 1) + s.uni(-a / 2, a / 2), s.uni(Rr, Rb), th));
  }
  for (int i = 0; i < per_set; ++i) {  // around the end caps
    const Real xe = i % 2 ? p.x0 : p.x1;
    pts.push_back(cyl(xe + s.uni(-4e-3, 4e-3), s.uni(Rr - 2e-3, Rb + 2e-3), s.uni(-kPi, kPi)));
  }
  return pts;
}

void check_against_brute(const HelicalFlight& f, int per_set) {
  const Brute brute(f);
  const auto pts = test_points(f, per_set);
  Real max_err = 0, max_nerr = 0;
  int n_normal = 0;
  for (const Vec3& p : pts) {
    const auto sp = f.closest_exact(p);
    const auto bf = brute.nearest(p);
    const Real err = std::abs(std::abs(sp.gap) - bf.d);
    max_err = std::max(max_err, err);
    ASSERT_LT(err, kTol) << "p = " << p.transpose() << " exact " << sp.gap << " brute " << bf.d
                         << " patch " << sp.patch;
    ASSERT_NEAR(sp.normal.norm(), 1.0, 1e-12);
    // Sign: negative exactly inside the solid band.
    EXPECT_EQ(sp.gap < 0, f.inside(p) && sp.gap != 0) << p.transpose();
    if (bf.d > 1e-5 && bf.second > bf.d + 1e-7) {
      const Vec3 nb = (sp.gap < 0 ? (bf.q - p) : (p - bf.q)) / bf.d;
      const Real nerr = (sp.normal - nb).norm();
      max_nerr = std::max(max_nerr, nerr);
      ++n_normal;
      ASSERT_LT(nerr, 1e-5) << "p = " << p.transpose() << " patch " << sp.patch;
    }
  }
  std::printf("[flight] %zu points: max |gap_exact - gap_brute| = %.3e m (tol %.1e), "
              "max normal error %.2e over %d points\n",
              pts.size(), max_err, kTol, max_nerr, n_normal);
}
}  // namespace

TEST(HelicalFlight, ExactMatchesBruteForceTable2) {
  const HelicalFlight f(table2());
  check_against_brute(f, 150);
}

TEST(HelicalFlight, ExactMatchesBruteForceTwoStartsAxialThickness) {
  auto prm = table2(2);
  prm.thickness_kind = FlightThickness::Axial;
  prm.thickness = 0.006;
  prm.x1 = 2 * prm.lead;
  const HelicalFlight f(prm);
  check_against_brute(f, 70);
}

TEST(HelicalFlight, NormalThicknessConversion) {
  const auto prm = table2();
  const HelicalFlight f(prm);
  const Real rm = 0.5 * (prm.root_radius + prm.barrel_radius);
  EXPECT_NEAR(f.normal_thickness_at(rm), prm.thickness, 1e-15);
  // a = e / cos φ(R̄): 5.08 mm / cos 21.697° = 5.4675 mm.
  EXPECT_NEAR(f.axial_thickness(), 0.00508 / std::cos(21.697 * kPi / 180), 2e-8);
  EXPECT_NEAR(f.helix_angle(prm.barrel_radius) * 180 / kPi, 17.657, 1e-3);
}

TEST(HelicalFlight, SeedApproximationErrorWithinDerivedBound) {
  // 3 mm pellets touching a flank face: centres at normal distance (0, r_p] from a flank point
  // whose radius leaves the pellet on the face (Table 2 geometry).
  const HelicalFlight f(table2());
  const auto& p = f.params();
  const Real rp = 0.5 * kPellet, b = f.helix_b(), a = f.axial_thickness();
  Sampler s;
  Real max_err = 0, sum2 = 0, max_rel = 0;
  int n = 0;
  for (int i = 0; i < 3000; ++i) {
    const Real th = s.uni(-kPi, kPi), r = s.uni(p.root_radius + rp, p.barrel_radius - rp);
    const int side = i % 2 ? 1 : -1;
    const Vec3 q = cyl(p.x0 + b * (th - p.start_angle) + side * a / 2 + p.lead, r, th);
    const Vec3 nrm = Vec3(r, b * std::sin(th), -b * std::cos(th)).normalized() * side;
    const Vec3 c = q + s.uni(0.05 * rp, rp) * nrm;
    const auto ex = f.closest_exact(c);
    const auto ap = f.closest_seed_approximate(c);
    ASSERT_TRUE(ex.patch == HelicalFlight::kPushingFlank ||
                ex.patch == HelicalFlight::kTrailingFlank);
    ASSERT_EQ(ap.patch, ex.patch);
    const Real err = ap.gap - ex.gap;
    const Real rho = std::hypot(c.y(), c.z());
    const Real sphi = std::sin(f.helix_angle(rho));
    const Real bound = ap.gap * ap.gap * ap.gap * std::pow(sphi, 4) / (6 * rho * rho);
    ASSERT_GE(err, -1e-15) << "tangent plane must not understate the gap";
    ASSERT_LE(err, 1.5 * bound + 1e-15) << "rho " << rho << " gap " << ap.gap;
    EXPECT_LT((ap.normal - ex.normal).norm(), 2 * ap.gap / rho);
    max_err = std::max(max_err, err);
    max_rel = std::max(max_rel, err / ex.gap);
    sum2 += err * err;
    ++n;
  }
  std::printf("[flight] seed tangent-plane approximation, 3 mm pellets on the flanks (Table 2): "
              "max error %.3e m, RMS %.3e m, max relative %.2e; bound at the root %.3e m\n",
              max_err, std::sqrt(sum2 / n), max_rel,
              rp * rp * rp * std::pow(std::sin(f.helix_angle(p.root_radius)), 4) /
                  (6 * p.root_radius * p.root_radius));
}

TEST(HelicalFlight, MaybeWithinNeverRejectsAContact) {
  const HelicalFlight f(table2());
  const auto pts = test_points(f, 400);
  Sampler s;
  int rejected = 0;
  for (const Vec3& p : pts) {
    const Real gap = f.closest_exact(p).gap;
    for (Real cutoff : {0.3e-3, 1.5e-3, 5e-3}) {
      const bool mw = f.maybe_within(p, cutoff);
      if (gap < cutoff) {
        ASSERT_TRUE(mw) << p.transpose() << " gap " << gap << " cutoff " << cutoff;
      }
      rejected += !mw;
    }
  }
  // and it does reject something (most channel points are far from the flight)
  EXPECT_GT(rejected, static_cast<int>(pts.size()) / 3);
}

TEST(HelicalFlight, RefusesImpossibleGeometry) {
  auto prm = table2();
  prm.thickness = 0.06;
  EXPECT_THROW(HelicalFlight{prm}, std::invalid_argument);
  prm = table2();
  prm.root_radius = prm.barrel_radius;
  EXPECT_THROW(HelicalFlight{prm}, std::invalid_argument);
}

namespace fz::dem {
namespace {
// The neighbour lists of a turning screw rely on this: away from its end caps, turning the flight
// by dθ about its axis moves no surface point by more than b |dθ| (b = L / 2π), since the turned
// band is the same band shifted along the axis. So the gap of any point changes by at most
// b |dθ| — and the bound is reached (a point on a flank sees the whole shift along its normal
// times cos of the helix angle), so R_b |dθ| would be needlessly loose.
TEST(HelicalFlight, TurningChangesAGapByAtMostTheAxialShift) {
  HelicalFlightParams prm;
  prm.root_radius = 0.01524;
  prm.barrel_radius = 0.0254;
  prm.lead = 0.0508;
  prm.thickness = 0.00508;
  prm.x0 = -0.2;
  prm.x1 = 0.3;  // caps far from the sampled points
  const HelicalFlight f(prm);
  Random rng(21);
  Real worst_ratio = 0;
  for (int k = 0; k < 4000; ++k) {
    const Real r = rng.uniform(0.0, 0.03), th = rng.uniform(-M_PI, M_PI);
    const Vec3 p(rng.uniform(0.0, 0.1), r * std::cos(th), r * std::sin(th));
    const Real dth = rng.uniform(-0.05, 0.05);
    // Turning the flight by dth = evaluating the fixed flight at the point turned by -dth.
    const Vec3 q(p.x(), std::cos(-dth) * p.y() - std::sin(-dth) * p.z(),
                 std::sin(-dth) * p.y() + std::cos(-dth) * p.z());
    const Real change = std::abs(f.closest(q).gap - f.closest(p).gap);
    const Real bound = f.helix_b() * std::abs(dth);
    ASSERT_LE(change, bound * (1 + 1e-9) + 1e-15) << "point " << p.transpose() << " dθ " << dth;
    if (bound > 0) worst_ratio = std::max(worst_ratio, change / bound);
  }
  EXPECT_GT(worst_ratio, 0.9);  // the bound is nearly reached: it is the right one, not a loose one
  EXPECT_LT(f.helix_b(), 0.5 * prm.barrel_radius);
}
}  // namespace
}  // namespace fz::dem
