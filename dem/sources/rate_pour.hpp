// A pour at a steady rate, as from a funnel: pellets inserted in batches every `interval_steps`
// steps, at random non-overlapping places inside a region (the funnel's outlet) and clear of
// everything there, so that by time t the pour has placed floor(rate t) pellets (up to `total`).
// A batch that finds no room leaves the rest for the next (the count follows the rate whenever
// there is room). Each batch draws from its own generator, seeded from the case's seed and the
// batch's index, and the count placed so far is the system's ledger: a run resumed from a
// checkpoint pours exactly what the run that never stopped poured.
#pragma once
#include <cstdint>

#include "dem/engine/insertion.hpp"

namespace fz::dem {

struct RatePourParams {
  InsertRequest batch;           // region, size, density, velocity, shape (its count unused)
  Real pellets_per_second = 0;
  std::uint64_t total = 0;       // pellets in all
  std::uint64_t interval_steps = 200;
  std::uint64_t seed = 1;
};

class RatePour {
 public:
  explicit RatePour(const RatePourParams& params);

  // Pellets due by time t: min(total, floor(rate t)).
  std::uint64_t due(Real time) const;
  // Pellets poured so far (the ledger's insertions over the members per pellet).
  std::uint64_t poured(const System& sys) const;
  // At a multiple of interval_steps: inserts what is due and not yet placed; returns how many.
  std::uint64_t pour(System& sys) const;
  // Runs n steps, pouring at every multiple of interval_steps on the way (`run` steps the system
  // k steps, e.g. with observers around each).
  template <class Run>
  void advance(System& sys, std::uint64_t n, Run&& run) const {
    while (n > 0) {
      const std::uint64_t s = sys.steps(), i = params_.interval_steps;
      if (s % i == 0) pour(sys);
      const std::uint64_t k = std::min<std::uint64_t>(n, i - s % i);
      run(k);
      n -= k;
    }
  }
  const RatePourParams& params() const { return params_; }

 private:
  RatePourParams params_;
  std::uint64_t members_ = 1;  // spheres per pellet
};

}  // namespace fz::dem
