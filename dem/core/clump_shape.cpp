// Mass properties of a union of spheres by bracketing quadrature (see clump_shape.hpp), the move
// to the principal frame, and the lentil and cylinder presets.
#include "dem/core/clump_shape.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <stdexcept>
#include <string>

#include <Eigen/Eigenvalues>

namespace fz::dem {

namespace {

struct Interval {
  Real a, b;
};

// Integrals over the union of the intervals (merged in place) of X^0, X^1, X^2 (X = x - x0),
// and of the positive and negative parts of X: {X^0, X, X^2, X+, X-}.
std::array<Real, 5> union_powers(std::array<Interval, 8>& iv, std::size_t n, Real x0) {
  std::array<Real, 5> m{0, 0, 0, 0, 0};
  if (n == 0) return m;
  for (std::size_t k = 1; k < n; ++k)  // insertion sort by start: at most 8 intervals
    for (std::size_t j = k; j > 0 && iv[j].a < iv[j - 1].a; --j) std::swap(iv[j], iv[j - 1]);
  auto add = [&](Real a, Real b) {
    const Real A = a - x0, B = b - x0;
    m[0] += B - A;
    m[1] += 0.5 * (B * B - A * A);
    m[2] += (B * B * B - A * A * A) / 3;
    const Real Ap = std::max(A, Real(0)), Bp = std::max(B, Real(0));
    const Real An = std::min(A, Real(0)), Bn = std::min(B, Real(0));
    m[3] += 0.5 * (Bp * Bp - Ap * Ap);
    m[4] += 0.5 * (An * An - Bn * Bn);
  };
  Real a = iv[0].a, b = iv[0].b;
  for (std::size_t k = 1; k < n; ++k) {
    if (iv[k].a > b) {
      add(a, b);
      a = iv[k].a;
      b = iv[k].b;
    } else {
      b = std::max(b, iv[k].b);
    }
  }
  add(a, b);
  return m;
}

// Integral over [y0, y1] of the positive and negative parts of Y^q (Y = y - c).
struct Parts {
  Real pos, neg;
};
Parts cell_power(Real y0, Real y1, Real c, int q) {
  const Real A = y0 - c, B = y1 - c;
  if (q == 0) return {B - A, 0};
  if (q == 2) return {(B * B * B - A * A * A) / 3, 0};
  const Real Ap = std::max(A, Real(0)), Bp = std::max(B, Real(0));
  const Real An = std::min(A, Real(0)), Bn = std::min(B, Real(0));
  return {0.5 * (Bp * Bp - Ap * Ap), 0.5 * (An * An - Bn * Bn)};
}

// Intervals [lo, hi] and the arithmetic the tensor about the centre of mass needs.
struct Iv {
  Real lo, hi;
};
Iv operator-(Iv a, Iv b) { return {a.lo - b.hi, a.hi - b.lo}; }
Iv operator+(Iv a, Iv b) { return {a.lo + b.lo, a.hi + b.hi}; }
Iv operator*(Iv a, Iv b) {
  const Real p[4] = {a.lo * b.lo, a.lo * b.hi, a.hi * b.lo, a.hi * b.hi};
  return {*std::min_element(p, p + 4), *std::max_element(p, p + 4)};
}
Iv operator/(Iv a, Iv b) {  // b > 0
  return a * Iv{1 / b.hi, 1 / b.lo};
}

void check_members(const std::vector<Vec3>& c, const std::vector<Real>& r) {
  if (c.empty() || c.size() != r.size() || c.size() > 8)
    throw std::invalid_argument("clump: 1 to 8 member spheres, one radius each");
  for (Real x : r)
    if (!(x > 0)) throw std::invalid_argument("clump: member radii must be > 0");
  // Connected: every member reachable from the first through overlaps.
  std::vector<bool> seen(c.size(), false);
  std::vector<std::size_t> stack{0};
  seen[0] = true;
  while (!stack.empty()) {
    const std::size_t i = stack.back();
    stack.pop_back();
    for (std::size_t j = 0; j < c.size(); ++j)
      if (!seen[j] && (c[i] - c[j]).norm() < r[i] + r[j]) {
        seen[j] = true;
        stack.push_back(j);
      }
  }
  if (std::find(seen.begin(), seen.end(), false) != seen.end())
    throw std::invalid_argument("clump: the member spheres must overlap into one body");
}

}  // namespace

UnionMoments union_moments(const std::vector<Vec3>& c, const std::vector<Real>& r, int cells,
                           const Vec3& origin) {
  check_members(c, r);
  const std::size_t n = c.size();
  Vec3 lo = c[0] - Vec3::Constant(r[0]), hi = c[0] + Vec3::Constant(r[0]);
  for (std::size_t k = 1; k < n; ++k) {
    lo = lo.cwiseMin(c[k] - Vec3::Constant(r[k]));
    hi = hi.cwiseMax(c[k] + Vec3::Constant(r[k]));
  }
  UnionMoments u;
  u.origin = origin;
  // The ten monomials X^p Y^q Z^r (p + q + r <= 2): 1, X, Y, Z, XX, YY, ZZ, XY, XZ, YZ.
  static constexpr int P[10] = {0, 1, 0, 0, 2, 0, 0, 1, 1, 0};
  static constexpr int Q[10] = {0, 0, 1, 0, 0, 2, 0, 1, 0, 1};
  static constexpr int R[10] = {0, 0, 0, 1, 0, 0, 2, 0, 1, 1};
  Real acc[3][10] = {};
  const Real hy = (hi.y() - lo.y()) / cells, hz = (hi.z() - lo.z()) / cells;
  std::array<Interval, 8> in_lo{}, in_mid{}, in_hi{};
  for (int jy = 0; jy < cells; ++jy) {
    const Real y0 = lo.y() + jy * hy, y1 = y0 + hy, ym = y0 + 0.5 * hy;
    const Parts Y[3] = {cell_power(y0, y1, origin.y(), 0), cell_power(y0, y1, origin.y(), 1),
                        cell_power(y0, y1, origin.y(), 2)};
    for (int jz = 0; jz < cells; ++jz) {
      const Real z0 = lo.z() + jz * hz, z1 = z0 + hz, zm = z0 + 0.5 * hz;
      std::size_t nl = 0, nm = 0, nh = 0;
      for (std::size_t k = 0; k < n; ++k) {
        const Real cy = c[k].y(), cz = c[k].z(), r2 = r[k] * r[k];
        const Real ny = std::max({Real(0), y0 - cy, cy - y1}), nz = std::max({Real(0), z0 - cz, cz - z1});
        const Real fy = std::max(std::abs(y0 - cy), std::abs(y1 - cy));
        const Real fz = std::max(std::abs(z0 - cz), std::abs(z1 - cz));
        const Real near2 = ny * ny + nz * nz, far2 = fy * fy + fz * fz;
        const Real mid2 = (ym - cy) * (ym - cy) + (zm - cz) * (zm - cz);
        if (near2 < r2) {
          const Real s = std::sqrt(r2 - near2);
          in_hi[nh++] = {c[k].x() - s, c[k].x() + s};
        }
        if (mid2 < r2) {
          const Real s = std::sqrt(r2 - mid2);
          in_mid[nm++] = {c[k].x() - s, c[k].x() + s};
        }
        if (far2 < r2) {
          const Real s = std::sqrt(r2 - far2);
          in_lo[nl++] = {c[k].x() - s, c[k].x() + s};
        }
      }
      if (nh == 0) continue;
      const Parts Z[3] = {cell_power(z0, z1, origin.z(), 0), cell_power(z0, z1, origin.z(), 1),
                          cell_power(z0, z1, origin.z(), 2)};
      const auto xl = union_powers(in_lo, nl, origin.x());
      const auto xm = union_powers(in_mid, nm, origin.x());
      const auto xh = union_powers(in_hi, nh, origin.x());
      const Real Ym = ym - origin.y(), Zm = zm - origin.z(), area = hy * hz;
      for (int t = 0; t < 10; ++t) {
        // W = Y^q Z^r over the cell, split by sign; X^p over the short and the long chords.
        const Parts& a = Y[Q[t]];
        const Parts& b = Z[R[t]];
        const Real wp = a.pos * b.pos + a.neg * b.neg, wn = a.pos * b.neg + a.neg * b.pos;
        Real xp_lo, xn_lo, xp_hi, xn_hi;
        if (P[t] == 1) {
          xp_lo = xl[3], xn_lo = xl[4], xp_hi = xh[3], xn_hi = xh[4];
        } else {
          xp_lo = xl[P[t]], xn_lo = 0, xp_hi = xh[P[t]], xn_hi = 0;
        }
        // g+ = X+ W+ + X- W-, g- = X+ W- + X- W+, each monotone in the chord set.
        const Real gp_lo = xp_lo * wp + xn_lo * wn, gp_hi = xp_hi * wp + xn_hi * wn;
        const Real gn_lo = xp_lo * wn + xn_lo * wp, gn_hi = xp_hi * wn + xn_hi * wp;
        acc[0][t] += gp_lo - gn_hi;
        acc[2][t] += gp_hi - gn_lo;
        acc[1][t] += xm[P[t]] * std::pow(Ym, Q[t]) * std::pow(Zm, R[t]) * area;
      }
    }
  }
  for (int s = 0; s < 3; ++s) {
    const Real* a = acc[s];
    u.m0[s] = a[0];
    u.m1[s] = Vec3(a[1], a[2], a[3]);
    u.m2[s] << a[4], a[7], a[8], a[7], a[5], a[9], a[8], a[9], a[6];
  }
  return u;
}

namespace {

// Collinear members: the union is a solid of revolution about the line, and its section radius
// is rho^2(t) = max_k (r_k^2 - (t - t_k)^2) = max_k (r_k^2 - t_k^2 + 2 t_k t) - t^2: the upper
// envelope of lines less t^2, so between consecutive break points (the lines' crossings and the
// spheres' ends) one sphere bounds the section and every moment is the integral of a polynomial
// of degree <= 4, which 3-point Gauss-Legendre integrates exactly.
ClumpShape collinear_clump(const std::vector<Vec3>& c, const std::vector<Real>& r, const Vec3& u) {
  const std::size_t n = c.size();
  std::vector<Real> t(n);
  for (std::size_t k = 0; k < n; ++k) t[k] = (c[k] - c[0]).dot(u);
  Real lo = t[0] - r[0], hi = t[0] + r[0];
  std::vector<Real> cut;
  for (std::size_t k = 0; k < n; ++k) {
    lo = std::min(lo, t[k] - r[k]);
    hi = std::max(hi, t[k] + r[k]);
    cut.push_back(t[k] - r[k]);
    cut.push_back(t[k] + r[k]);
    for (std::size_t j = k + 1; j < n; ++j)
      if (t[j] != t[k])
        cut.push_back(((r[k] * r[k] - t[k] * t[k]) - (r[j] * r[j] - t[j] * t[j])) / (2 * (t[j] - t[k])));
  }
  std::sort(cut.begin(), cut.end());
  const Real gx[3] = {-std::sqrt(0.6), 0, std::sqrt(0.6)}, gw[3] = {5.0 / 9, 8.0 / 9, 5.0 / 9};
  Real V = 0, M1 = 0, M2 = 0, F2 = 0;  // integrals of f, t f, t^2 f, f^2 (f = rho^2)
  Real a = lo;
  cut.push_back(hi);
  for (Real b : cut) {
    b = std::clamp(b, lo, hi);
    if (b <= a) continue;
    // The bounding sphere on (a, b): the one largest at the midpoint.
    const Real mid = 0.5 * (a + b);
    std::size_t kk = 0;
    for (std::size_t k = 1; k < n; ++k)
      if (r[k] * r[k] - (mid - t[k]) * (mid - t[k]) > r[kk] * r[kk] - (mid - t[kk]) * (mid - t[kk])) kk = k;
    for (int g = 0; g < 3; ++g) {
      const Real x = mid + 0.5 * (b - a) * gx[g], w = 0.5 * (b - a) * gw[g];
      const Real f = std::max(Real(0), r[kk] * r[kk] - (x - t[kk]) * (x - t[kk]));
      V += w * f;
      M1 += w * x * f;
      M2 += w * x * x * f;
      F2 += w * f * f;
    }
    a = b;
  }
  V *= std::numbers::pi;
  M1 *= std::numbers::pi;
  M2 *= std::numbers::pi;
  F2 *= std::numbers::pi;
  const Real tc = M1 / V;
  const Real axial = 0.5 * F2;                          // integral of rho^2 dV about the line
  const Real transverse = (M2 - V * tc * tc) + 0.25 * F2;  // about a normal through the centre
  // A frame: the line and two normals to it.
  const Vec3 e1 = u.unitOrthogonal(), e2 = u.cross(e1);
  Eigen::Matrix<Real, 3, 3> E;
  ClumpShape s;
  if (axial <= transverse) {
    E << u, e1, e2;
    s.inertia = Vec3(axial, transverse, transverse);
  } else {
    E << e1, e2, u;
    s.inertia = Vec3(transverse, transverse, axial);
  }
  s.volume = V;
  s.radius = r;
  const Vec3 com = c[0] + tc * u;
  for (std::size_t k = 0; k < n; ++k) {
    s.offset.push_back(E.transpose() * (c[k] - com));
    s.bounding_radius = std::max(s.bounding_radius, s.offset.back().norm() + r[k]);
  }
  s.exact = true;
  return s;
}

// The unit direction of the line through all centres, or zero when they are not on one line.
Vec3 common_line(const std::vector<Vec3>& c, const std::vector<Real>& r) {
  Real scale = 0;
  for (Real x : r) scale = std::max(scale, x);
  std::size_t far = 0;
  for (std::size_t k = 1; k < c.size(); ++k)
    if ((c[k] - c[0]).norm() > (c[far] - c[0]).norm()) far = k;
  if ((c[far] - c[0]).norm() < 1e-12 * scale) return Vec3::UnitX();  // concentric
  const Vec3 u = (c[far] - c[0]).normalized();
  for (const auto& x : c) {
    const Vec3 d = x - c[0];
    if ((d - u * u.dot(d)).norm() > 1e-12 * scale) return Vec3::Zero();
  }
  return u;
}

}  // namespace

ClumpShape make_clump(const std::vector<Vec3>& centres, const std::vector<Real>& radii, int cells) {
  check_members(centres, radii);
  if (cells <= 0) {  // exact where the centres are collinear
    const Vec3 u = common_line(centres, radii);
    if (u.squaredNorm() > 0) return collinear_clump(centres, radii, u);
    cells = 400;
  }
  // Two passes: the centre of mass from moments about the centres' centroid, then every moment
  // about that centre (first moments near zero: no cancellation in the intervals below).
  Vec3 g = Vec3::Zero();
  for (const auto& x : centres) g += x / static_cast<Real>(centres.size());
  const UnionMoments first = union_moments(centres, radii, cells, g);
  const Vec3 o = g + first.m1[1] / first.m0[1];
  const UnionMoments u = union_moments(centres, radii, cells, o);
  const Real V = u.m0[1];
  const Vec3 c = u.m1[1] / V;  // centre of mass from o (rounding small)
  // S = M2 - M1 M1^T / M0 about the centre of mass, J = tr(S) 1 - S, as values and intervals.
  const Eigen::Matrix<Real, 3, 3> S = u.m2[1] - u.m1[1] * u.m1[1].transpose() / V;
  const Iv m0{u.m0[0], u.m0[2]};
  Iv Si[3][3];
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j)
      Si[i][j] = Iv{u.m2[0](i, j), u.m2[2](i, j)} -
                 Iv{u.m1[0][i], u.m1[2][i]} * Iv{u.m1[0][j], u.m1[2][j]} / m0;
  const Eigen::Matrix<Real, 3, 3> J = S.trace() * Eigen::Matrix<Real, 3, 3>::Identity() - S;
  Real frob2 = 0;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) {
      const Iv b = i == j ? Si[(i + 1) % 3][(i + 1) % 3] + Si[(i + 2) % 3][(i + 2) % 3]
                          : Iv{-Si[i][j].hi, -Si[i][j].lo};
      const Real e = std::max(b.hi - J(i, j), J(i, j) - b.lo);
      frob2 += e * e;
    }
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix<Real, 3, 3>> eig(J);
  Eigen::Matrix<Real, 3, 3> E = eig.eigenvectors();
  if (E.determinant() < 0) E.col(2) = -E.col(2);  // a right-handed principal frame
  ClumpShape s;
  s.volume = V;
  s.volume_error = std::max(u.m0[2] - V, V - u.m0[0]);
  s.inertia = eig.eigenvalues();
  s.inertia_error = std::sqrt(frob2);
  s.radius = radii;
  for (std::size_t k = 0; k < centres.size(); ++k) {
    s.offset.push_back(E.transpose() * (centres[k] - o - c));
    s.bounding_radius = std::max(s.bounding_radius, s.offset.back().norm() + radii[k]);
  }
  return s;
}

ClumpShape ClumpShape::scaled_to_volume(Real target) const {
  const Real k = std::cbrt(target / volume);
  ClumpShape s = *this;
  for (auto& b : s.offset) b *= k;
  for (auto& r : s.radius) r *= k;
  const Real k3 = k * k * k, k5 = k3 * k * k;
  s.volume *= k3;
  s.volume_error *= k3;
  s.inertia *= k5;
  s.inertia_error *= k5;
  s.bounding_radius *= k;
  return s;
}

ClumpShape lentil_clump(int spheres, Real aspect) {
  if (spheres < 3 || spheres > 4)
    throw std::invalid_argument("lentil clump: 3 or 4 spheres");
  if (!(aspect >= 0.5 && aspect <= 0.95))
    throw std::invalid_argument("lentil clump: aspect (thickness / diameter) in [0.5, 0.95]");
  // Thickness 2r, diameter of the circumscribed circle 2 (a + r): a = r (1 / aspect - 1).
  const Real a = 1 / aspect - 1;
  std::vector<Vec3> c;
  for (int k = 0; k < spheres; ++k) {
    const Real phi = 2 * std::numbers::pi * k / spheres;
    c.emplace_back(a * std::cos(phi), a * std::sin(phi), 0);
  }
  return make_clump(c, std::vector<Real>(spheres, 1.0));
}

ClumpShape cylinder_clump(int spheres, Real aspect) {
  if (spheres < 2 || spheres > 4)
    throw std::invalid_argument("cylinder clump: 2 to 4 spheres");
  // Length (n - 1) s + 2r, diameter 2r: s = 2r (aspect - 1) / (n - 1); overlapping needs s < 2r.
  const Real hi = std::min<Real>(3, 0.95 * spheres + 0.05);
  if (!(aspect >= 1.05 && aspect <= hi))
  {
    char msg[96];
    std::snprintf(msg, sizeof msg, "cylinder clump: aspect (length / diameter) in [1.05, %.2f] for %d spheres", hi, spheres);
    throw std::invalid_argument(msg);
  }
  const Real s = 2 * (aspect - 1) / (spheres - 1);
  std::vector<Vec3> c;
  for (int k = 0; k < spheres; ++k) c.emplace_back(k * s, 0, 0);
  return make_clump(c, std::vector<Real>(spheres, 1.0));
}

}  // namespace fz::dem
