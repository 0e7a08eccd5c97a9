// Verlet list construction from the cell grid (27-cell stencil, id-ordered ownership).
#include "dem/neighbours/verlet_list.hpp"

#include <algorithm>
#include <cmath>

#include <omp.h>

namespace fz::dem {

void VerletList::build(const Particles& p, const CellGrid& grid, Real skin, Real period) {
  const std::size_t n = p.size();
  skin_ = skin;
  x_build_ = p.x;
  row_start.assign(n + 1, 0);

  // Each thread collects the rows of a contiguous block of particles; blocks are concatenated in
  // order, so the list is the same for any thread count.
  const int nt = omp_get_max_threads();
  std::vector<std::vector<std::uint32_t>> part(nt);
  std::vector<std::uint32_t> count(n, 0);
#pragma omp parallel num_threads(nt) if (n > 4096)
  {
    const int t = omp_get_thread_num(), nth = omp_get_num_threads();
    const std::size_t b = n * t / nth, e = n * (t + 1) / nth;
    auto& out = part[t];
    out.clear();
    std::vector<std::uint32_t> row;
    for (std::size_t i = b; i < e; ++i) {
      int ci, cj, ck;
      grid.coords(grid.cell_of(p.x[i]), ci, cj, ck);
      row.clear();
      for (int dk = -1; dk <= 1; ++dk) {
        const int k = ck + dk;
        if (k < 0 || k >= grid.nz()) continue;
        for (int dj = -1; dj <= 1; ++dj) {
          const int j = cj + dj;
          if (j < 0 || j >= grid.ny()) continue;
          for (int di = -1; di <= 1; ++di) {
            const int ii = grid.wrap_x(ci + di);
            if (ii < 0) continue;
            const std::size_t c = grid.index(ii, j, k);
            for (std::uint32_t s = grid.start(c); s < grid.start(c + 1); ++s) {
              const std::uint32_t q = grid.order()[s];
              if (p.id[q] <= p.id[i]) continue;
              const Real cut = p.radius[i] + p.radius[q] + skin;
              Vec3 d = p.x[q] - p.x[i];
              if (period > 0) d.x() -= period * std::nearbyint(d.x() / period);
              if (d.squaredNorm() < cut * cut) row.push_back(q);
            }
          }
        }
      }
      std::sort(row.begin(), row.end());
      count[i] = static_cast<std::uint32_t>(row.size());
      out.insert(out.end(), row.begin(), row.end());
    }
  }
  for (std::size_t i = 0; i < n; ++i) row_start[i + 1] = row_start[i] + count[i];
  partner.clear();
  partner.reserve(row_start[n]);
  for (const auto& v : part) partner.insert(partner.end(), v.begin(), v.end());
  build_reverse();
}

void VerletList::drop_pairs(const std::vector<std::uint8_t>& drop) {
  const std::size_t n = row_start.size() - 1;
  std::uint32_t out = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const std::uint32_t b = row_start[i], e = row_start[i + 1];
    row_start[i] = out;
    for (std::uint32_t q = b; q < e; ++q)
      if (!drop[q]) partner[out++] = partner[q];
  }
  row_start[n] = out;
  partner.resize(out);
  build_reverse();
}

void VerletList::build_reverse() {
  const std::size_t n = row_start.size() - 1;
  rev_start.assign(n + 1, 0);
  for (auto j : partner) ++rev_start[j + 1];
  for (std::size_t i = 0; i < n; ++i) rev_start[i + 1] += rev_start[i];
  rev_pair.resize(partner.size());
  std::vector<std::uint32_t> fill(rev_start.begin(), rev_start.end() - 1);
  for (std::uint32_t q = 0; q < partner.size(); ++q) rev_pair[fill[partner[q]]++] = q;
}

bool VerletList::stale(const Particles& p, Real extra_motion) const {
  if (p.size() != x_build_.size()) return true;
  const Real lim = 0.5 * skin_ - extra_motion;
  if (lim <= 0) return true;
  const Real lim2 = lim * lim;
  const std::size_t n = p.size();
  int any = 0;
#pragma omp parallel for schedule(static) reduction(| : any) if (n > 4096)
  for (std::size_t i = 0; i < n; ++i) any |= (p.x[i] - x_build_[i]).squaredNorm() > lim2;
  return any != 0;
}

}  // namespace fz::dem
