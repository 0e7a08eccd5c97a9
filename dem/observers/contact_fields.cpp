// Coordination numbers and Love–Weber moments from one step's contact record.
#include "dem/observers/contact_fields.hpp"

#include <algorithm>

namespace fz::dem {

Coordination coordination(std::size_t n, const ContactRecord& record) {
  Coordination c;
  c.pairs.assign(n, 0);
  c.walls.assign(n, 0);
  for (const auto& r : record.pairs)
    if (r.normal > 0) {
      ++c.pairs[r.i];
      ++c.pairs[r.j];
    }
  for (const auto& r : record.walls)
    if (r.normal > 0) ++c.walls[r.i];
  return c;
}

std::vector<double> coordination_distribution(const Coordination& c, int max_k, bool with_walls) {
  const std::size_t n = c.pairs.size();
  if (n == 0) return {};
  std::vector<double> f(static_cast<std::size_t>(max_k) + 1, 0.0);
  for (std::size_t i = 0; i < n; ++i) {
    const int k = c.pairs[i] + (with_walls ? c.walls[i] : 0);
    f[static_cast<std::size_t>(std::min(k, max_k))] += 1;
  }
  for (auto& x : f) x /= static_cast<double>(n);
  return f;
}

std::vector<Mat3> love_weber_moments(std::size_t n, const ContactRecord& record,
                                     const std::vector<Vec3>& positions) {
  std::vector<Mat3> m(n, Mat3::Zero());
  for (const auto& r : record.pairs) {
    // Branch vectors centre -> contact point: l_i = point - x_i; for j the point seen from x_j
    // is l_i - d (minimum image), and j carries the opposite force.
    const Vec3 li = r.point - positions[r.i];
    const Vec3 lj = li - r.branch;
    m[r.i] += li * r.force_on_i.transpose();
    m[r.j] -= lj * r.force_on_i.transpose();
  }
  for (const auto& r : record.walls) m[r.i] += (r.point - positions[r.i]) * r.force_on_i.transpose();
  return m;
}

}  // namespace fz::dem
