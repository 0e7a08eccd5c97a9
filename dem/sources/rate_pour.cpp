// The steady pour (see rate_pour.hpp).
#include "dem/sources/rate_pour.hpp"

#include <cmath>
#include <stdexcept>

namespace fz::dem {

RatePour::RatePour(const RatePourParams& params) : params_(params) {
  if (!(params_.pellets_per_second > 0) || params_.interval_steps == 0)
    throw std::invalid_argument("rate pour: rate and interval must be positive");
  if (params_.batch.clump) members_ = params_.batch.clump->size();
}

std::uint64_t RatePour::due(Real time) const {
  const Real n = std::floor(params_.pellets_per_second * time * (1 + 1e-12));
  return n >= static_cast<Real>(params_.total) ? params_.total
                                                : static_cast<std::uint64_t>(std::max(Real(0), n));
}

std::uint64_t RatePour::poured(const System& sys) const { return sys.ledger().inserted / members_; }

std::uint64_t RatePour::pour(System& sys) const {
  const std::uint64_t have = poured(sys), want = due(sys.time());
  if (want <= have) return 0;
  InsertRequest req = params_.batch;
  req.count = want - have;
  // splitmix-style mixing of the batch index into the seed: batches draw independent streams.
  const std::uint64_t batch = sys.steps() / params_.interval_steps;
  Random rng(params_.seed ^ (0x9E3779B97F4A7C15ull * (batch + 1)));
  return insert_random(sys, req, rng).inserted;
}

}  // namespace fz::dem
