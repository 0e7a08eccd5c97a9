// The feed-limit verdict of an extruder run (see the header).
#include "app/observe/feed_limit.hpp"
#include "app/config/case_config.hpp"

#include <cmath>
#include <numbers>

#include "app/scene/extruder_scene.hpp"

namespace fz::coupling {

std::string judge_feed_limit(const FeedLimitFigures& f) {
  const bool full = f.packing_under_hopper >= kFullChannelPacking;
  const bool waiting = f.head_height >= f.diameter || f.backlog > 0;
  if (!waiting) return "feed";
  return full ? "screw" : "intake";
}

void report_feed_limit(const Case& c, const dem::System& sys, const ExtruderScene& ex,
                       const dem::ChannelProfile* along, Summary& s) {
  const std::optional<HopperConfig> hopper = read_config(c).hopper;
  if (!hopper || !along || along->observations() == 0) return;
  const HopperConfig& h = *hopper;
  const double xh = h.position, half = 0.5 * h.length;
  const double width = h.width;
  FeedLimitFigures f;

  // Channel under the opening: the along-channel bins whose centre lies under it, by volume.
  const auto d = along->result();
  const auto& xc = d.column("x_centre").values;
  const auto& pk = d.column("packing_fraction").values;
  const auto& vol = along->bin_volume();
  double sv = 0, vv = 0;
  for (std::size_t k = 0; k < pk.size(); ++k)
    if (std::abs(xc[k] - xh) <= half) {
      sv += pk[k] * vol[k];
      vv += vol[k];
    }
  if (!(vv > 0)) return;  // no bin under the opening (the channel starts downstream of it)
  f.packing_under_hopper = sv / vv;

  // Standing head: pellets in the throat above the barrel moving slower than sqrt(g d) (the feed's
  // falling pellets are faster), as the height of a bed at the random loose packing 0.55.
  const auto& p = sys.particles();
  double dsum = 0, vstand = 0;
  for (std::size_t k = 0; k < p.size(); ++k) dsum += 2 * p.radius[k];
  f.diameter = p.size() ? dsum / static_cast<double>(p.size()) : 0;
  const double slow = std::sqrt(sys.settings().gravity.norm() * f.diameter);
  for (std::size_t k = 0; k < p.size(); ++k) {
    const auto& x = p.x[k];
    if (x.z() > ex.barrel_radius && std::abs(x.x() - xh) <= half &&
        std::abs(x.y()) <= 0.5 * width && p.v[k].norm() < slow)
      vstand += 4.0 / 3.0 * std::numbers::pi * std::pow(p.radius[k], 3);
  }
  f.head_height = vstand / (0.55 * 2 * half * width);
  f.backlog = ex.feed ? ex.feed->backlog() : 0;

  const std::string verdict = judge_feed_limit(f);
  Summary b;
  b.set("verdict", verdict);
  b.set("packing_under_hopper", f.packing_under_hopper);
  b.set("full_channel_packing", kFullChannelPacking);
  b.set("standing_head_m", f.head_height);
  b.set("feed_backlog", f.backlog);
  b.set("about", verdict == "screw"
                     ? "screw-limited: the channel under the hopper is full and pellets wait "
                       "above it; the screw's conveying set the output"
                 : verdict == "intake"
                     ? "intake-limited: pellets wait in the hopper (standing head >= one "
                       "diameter, or a feed backlog) but the channel under it is not full; "
                       "the intake set the output"
                     : "feed-limited: every pellet due was placed and none stand in the "
                       "hopper; the feed rate set the output");
  s.set("feed_limit", b);
}

}  // namespace fz::coupling
