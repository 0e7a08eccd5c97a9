// The hopper feed: inserts pellets at random, non-overlapping positions (seeded generator) in a
// box at the top of the hopper throat, in batches, at a rate given per 90 degrees of screw
// rotation (the seed's form) or as a mass rate, or so as to keep the throat filled to a level.
// Pellets that find no room in a batch are carried over to the next (the backlog), so the count
// inserted follows the declared rate exactly whenever there is room.
#pragma once
#include <cstdint>
#include <optional>

#include "dem/core/random.hpp"
#include "dem/engine/insertion.hpp"
#include "dem/engine/system.hpp"

namespace fz::dem {

enum class FeedMode { PerQuarterTurn, MassRate, Level };

struct HopperFeedParams {
  FeedMode mode = FeedMode::PerQuarterTurn;
  Real per_quarter_turn = 0;  // pellets per 90 degrees of screw rotation (PerQuarterTurn)
  Real mass_rate = 0;         // [kg/s] (MassRate)
  BoxRegion box;              // where pellets are inserted; for Level, the layer just below it
  std::uint64_t total = 0;    // stop once this many are inserted; 0 = no limit
  Real diameter = 3e-3;       // mean diameter [m]
  Real spread = 0;            // relative half-width of a uniform diameter distribution
  Real density = 945;         // [kg/m^3]
  Vec3 velocity = Vec3::Zero();
  std::uint64_t max_attempts = 200;  // per pellet, per batch
  std::optional<ClumpShape> clump;  // pellet shape (dem/core/clump_shape.hpp); absent: spheres
  Real level_fraction = 0.3;  // Level: fill the layer to this solid fraction (random insertion
                              // jams near 0.38)
};

class HopperFeed {
 public:
  explicit HopperFeed(const HopperFeedParams& params, std::uint64_t seed = 1);

  // One batch: inserts what is due after the screw has turned by `turned` [rad, >= 0] and `time`
  // [s] has passed since the feed started (Level: whatever the layer has room for). Returns the
  // number inserted now.
  std::uint64_t feed(System& sys, Real turned, Real time);

  // Pellets due by (turned, time) under the declared rate, capped by total.
  std::uint64_t due(Real turned, Real time) const;
  std::uint64_t inserted() const { return inserted_; }
  std::uint64_t backlog() const { return backlog_; }  // due but not placed at the last batch
  bool done() const { return params_.total > 0 && inserted_ >= params_.total; }
  Real mean_mass() const;  // [kg], over the size distribution
  const HopperFeedParams& params() const { return params_; }

  // Generator state, for checkpoints.
  Random& rng() { return rng_; }
  const Random& rng() const { return rng_; }
  void set_inserted(std::uint64_t n) { inserted_ = n; }

 private:
  HopperFeedParams params_;
  Random rng_;
  std::uint64_t inserted_ = 0;
  std::uint64_t backlog_ = 0;
};

}  // namespace fz::dem
