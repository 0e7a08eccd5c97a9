// Hopper feed batches: what is due from the rate, then random sequential insertion in the box.
#include "dem/sources/hopper_feed.hpp"

#include <cmath>
#include <numbers>
#include <stdexcept>

namespace fz::dem {

HopperFeed::HopperFeed(const HopperFeedParams& params, std::uint64_t seed)
    : params_(params), rng_(seed) {
  const Vec3 size = params_.box.hi - params_.box.lo;
  const Real dmax = params_.diameter * (1 + params_.spread);
  if (!(size.minCoeff() > dmax))
    throw std::invalid_argument("HopperFeed: the feed box is smaller than a pellet");
  if (params_.mode == FeedMode::PerQuarterTurn && !(params_.per_quarter_turn > 0))
    throw std::invalid_argument("HopperFeed: per_quarter_turn must be > 0");
  if (params_.mode == FeedMode::MassRate && !(params_.mass_rate > 0))
    throw std::invalid_argument("HopperFeed: mass_rate must be > 0");
}

Real HopperFeed::mean_mass() const {
  // d uniform in [d(1-s), d(1+s)]: E[d^3] = d^3 (1 + s^2).
  const Real d = params_.diameter, s = params_.spread;
  return params_.density * std::numbers::pi / 6 * d * d * d * (1 + s * s);
}

std::uint64_t HopperFeed::due(Real turned, Real time) const {
  Real n = 0;
  switch (params_.mode) {
    case FeedMode::PerQuarterTurn:
      // 1e-9: an angle summed step by step lands a hair below a whole quarter turn.
      n = std::floor(params_.per_quarter_turn * std::abs(turned) / (0.5 * std::numbers::pi) + 1e-9);
      break;
    case FeedMode::MassRate:
      n = std::floor(params_.mass_rate * time / mean_mass() + 1e-9);
      break;
    case FeedMode::Level:
      return params_.total > 0 ? params_.total : inserted_;  // limited by room, not by a rate
  }
  auto k = static_cast<std::uint64_t>(n);
  if (params_.total > 0) k = std::min(k, params_.total);
  return k;
}

std::uint64_t HopperFeed::feed(System& sys, Real turned, Real time) {
  if (done()) {
    backlog_ = 0;
    return 0;
  }
  InsertRequest req;
  req.region = params_.box;
  req.diameter = params_.diameter;
  req.spread = params_.spread;
  req.density = params_.density;
  req.velocity = params_.velocity;
  req.max_attempts = params_.max_attempts;
  req.clump = params_.clump ? &*params_.clump : nullptr;
  if (params_.mode == FeedMode::Level) {
    // Room in the layer: the pellets whose centre is in it already count against the fill.
    const auto& p = sys.particles();
    const BoxRegion& b = params_.box;
    Real solid = 0;
    for (std::size_t k = 0; k < p.size(); ++k) {
      const Vec3& x = p.x[k];
      if ((x.array() >= b.lo.array()).all() && (x.array() <= b.hi.array()).all())
        solid += params_.clump ? p.mass[k] / params_.density  // members overlap
                               : 4.0 / 3.0 * std::numbers::pi * std::pow(p.radius[k], 3);
    }
    const Real room = params_.level_fraction * region_volume(b) - solid;
    const Real vp = mean_mass() / params_.density;
    req.count = room > vp ? static_cast<std::uint64_t>(room / vp) : 0;
    if (params_.total > 0) req.count = std::min(req.count, params_.total - inserted_);
  } else {
    const std::uint64_t target = due(turned, time);
    req.count = target > inserted_ ? target - inserted_ : 0;
  }
  if (req.count == 0) {
    backlog_ = 0;
    return 0;
  }
  const InsertResult r = insert_random(sys, req, rng_);
  inserted_ += r.inserted;
  backlog_ = params_.mode == FeedMode::Level ? 0 : req.count - r.inserted;
  return r.inserted;
}

}  // namespace fz::dem
