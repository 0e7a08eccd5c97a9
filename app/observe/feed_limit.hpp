// Which part of the extruder set an extruder run's output: the feed (starve feeding: every pellet
// due was placed and none wait in the hopper), the intake (pellets wait in the hopper, as a
// standing head or a feed backlog, but the channel under the hopper is not full: the throat and
// the flights' intake cannot take them in as fast), or the screw (the channel under the hopper is
// full and pellets wait above it: the screw conveys what it can). summary.json's `feed_limit`
// block states the verdict with the figures it rests on; the rule is in docs/summary.md.
#pragma once
#include <cstdint>
#include <string>

#include "app/config/case.hpp"
#include "app/output/summary.hpp"
#include "dem/engine/system.hpp"
#include "dem/observers/channel_profile.hpp"

namespace fz::coupling {

struct ExtruderScene;

struct FeedLimitFigures {
  double packing_under_hopper = 0;  // window mean over the channel bins under the opening
  double head_height = 0;           // pellets standing in the throat, as a bed height [m]
  double diameter = 0;              // mean pellet diameter [m]
  std::uint64_t backlog = 0;        // pellets due but not placed at the last feed batch
};

// The rule: the channel is full when packing_under_hopper >= kFullChannelPacking; pellets wait
// when the standing head is at least one diameter or the backlog is above 0. Full and waiting:
// "screw"; waiting, not full: "intake"; not waiting: "feed".
constexpr double kFullChannelPacking = 0.45;
std::string judge_feed_limit(const FeedLimitFigures& f);

// Adds `feed_limit` to s for an extruder run with a hopper and channel observers; else nothing.
void report_feed_limit(const Case& c, const dem::System& sys, const ExtruderScene& ex,
                       const dem::ChannelProfile* along, Summary& s);

}  // namespace fz::coupling
