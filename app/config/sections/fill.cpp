// [fill]: how a screw channel is filled at the start: at random without overlap (particles.count,
// up to about 0.24 of the channel), or on a lattice clipped to the channel, to a degree of fill of
// its dense packing, a packing fraction or a count, then settled under gravity with the screw at
// rest (dem/sources/channel_packing.hpp). With a [hopper] (a fed section) only the lattice, to a
// degree of fill or a packing fraction: the channel starts full and the hopper feeds on top of it
// (particles.count is then the feed's total).
#include <fmt/format.h>
#include <fmt/ranges.h>

#include "app/config/case.hpp"
#include "app/config/case_config.hpp"
#include "app/config/schema.hpp"
#include "app/config/sections/pellet_source.hpp"

namespace fz::coupling {

void check_pellet_source(const Case& c, std::vector<std::string>& errors) {
  const bool screw = c.declared("screw"), hopper = c.declared("hopper");
  const bool initial = c.declared("initial");
  const bool count = c.has("particles.count");
  std::vector<std::string> stated;  // what states the initial pellets
  if (c.has("fill.degree_of_fill")) stated.push_back("fill.degree_of_fill");
  if (c.has("fill.packing_fraction")) stated.push_back("fill.packing_fraction");
  if (initial) stated.push_back("[initial]");
  if (c.declared("fill") && !screw)
    errors.push_back(fmt::format("{}: [fill] fills a screw channel; this case has no [screw]",
                                 c.where("fill")));
  // A fed section: the lattice fills the channel at the start and the hopper feeds on top of it;
  // particles.count is then the feed's total, so the fill states its own target.
  if (c.declared("fill") && screw && hopper) {
    if (c.text("fill.method") != "lattice")
      errors.push_back(fmt::format(
          "{}: fill.method = \"{}\" with a [hopper]: a fed channel is filled on the lattice "
          "(fill.method = \"lattice\" with fill.degree_of_fill or fill.packing_fraction); "
          "particles.count is the hopper feed's total",
          c.where("fill.method"), c.text("fill.method")));
    else if (stated.empty())
      errors.push_back(fmt::format(
          "{}: [fill] with a [hopper] needs fill.degree_of_fill (0 < f <= 1) or "
          "fill.packing_fraction (0 < phi <= 0.74): particles.count is the hopper feed's total, "
          "not the fill's",
          c.where("fill")));
    if (c.declared("prefill"))
      errors.push_back(fmt::format(
          "{}: [fill] and [prefill] (at {}) both make the starting bed (the pre-fill feeds "
          "particles.count pellets into an empty screw): keep one",
          c.where("fill"), c.where("prefill")));
    if (stated.size() > 1)
      errors.push_back(fmt::format("{}: {} both state the fill's target: give one",
                                   c.where(stated[0]), fmt::format("{}", fmt::join(stated, ", "))));
  }
  if (c.declared("fill") && initial)
    errors.push_back(
        fmt::format("{}: [fill] and [initial] (at {}) both place the initial "
                    "pellets: keep one",
                    c.where("fill"), c.where("initial")));
  const bool needs_count = hopper || (!screw && c.declared("insert"));
  if (needs_count) {
    if (!count)
      errors.push_back(
          fmt::format("{}: missing particles.count: the number of pellets to {}",
                      c.declared("particles") ? c.where("particles") : c.file().string(),
                      hopper ? "feed through the hopper" : "insert"));
    return;
  }
  if (!screw && !initial) return;  // no DEM scene to fill ([insert] missing is reported at run)
  if (count) stated.insert(stated.begin(), "particles.count");
  if (stated.empty())
    errors.push_back(fmt::format(
        "{}: missing particles.count: how many pellets fill the screw channel (or "
        "fill.degree_of_fill, fill.packing_fraction with fill.method = \"lattice\", or an "
        "[initial] file)",
        c.declared("particles") ? c.where("particles") : c.file().string()));
  if (stated.size() > 1)
    errors.push_back(fmt::format("{}: {} all state the initial pellets: give one",
                                 c.where(stated[0] == "[initial]" ? "initial" : stated[0]),
                                 fmt::format("{}", fmt::join(stated, ", "))));
}

SectionSpec fill_section() {
  const Condition lattice{"method", {"lattice"}};
  return {
      .name = "fill",
      .optional = true,
      .doc =
          "The initial fill of a screw channel. method = \"random\" places particles.count "
          "pellets at random without overlap (it stops near 0.24 of the seed's channel); "
          "\"lattice\" places them on a face-centred cubic lattice of touching pellets clipped "
          "to the channel, lowest sites first, then settles them under gravity with the screw "
          "at rest before t = 0. The lattice's target is fill.degree_of_fill, "
          "fill.packing_fraction or particles.count (one of them). With a [hopper] (a fed "
          "section: the channel starts full, the hopper feeds on top of it, e.g. feed.mode = "
          "\"level\" keeps the throat flooded) only the lattice, to fill.degree_of_fill or "
          "fill.packing_fraction (particles.count is the feed's total); the lattice fills the "
          "channel (the annulus between root and barrel), not the throat. The summary reports "
          "the packing reached and the time the fill took.",
      .keys =
          {
              {"fill.method", ValueType::String, "-", std::string("random"),
               Range::one_of({"random", "lattice"}), "How the pellets are placed."},
              {"fill.degree_of_fill", ValueType::Real, "", std::nullopt, Range::open_closed(0, 1),
               "Pellets as a fraction of the channel's dense packing (the most sites of the "
               "clipped lattice, over its offsets).",
               lattice, true},
              {"fill.packing_fraction", ValueType::Real, "", std::nullopt,
               Range::open_closed(0, 0.74),
               "Solid volume of the pellets over the channel's volume (the annulus between root "
               "and barrel less the flights); at most the dense packing.",
               lattice, true},
              {"fill.settle_time", ValueType::Real, "s", 0.05, Range::closed(0, 10),
               "Simulated settling under gravity with the screw at rest, before t = 0.", lattice},
          },
  };
}

// The section as the application reads it (app/config/case_config.hpp).
FillConfig read_fill(const Case& c) {
  FillConfig f;
  f.method = c.text("fill.method") == "lattice" ? FillConfig::Method::lattice
                                                : FillConfig::Method::random;
  if (c.has("fill.degree_of_fill")) f.degree_of_fill = c.real("fill.degree_of_fill");
  if (c.has("fill.packing_fraction")) f.packing_fraction = c.real("fill.packing_fraction");
  if (c.has("fill.settle_time")) f.settle_time = c.real("fill.settle_time");
  return f;
}

}  // namespace fz::coupling
