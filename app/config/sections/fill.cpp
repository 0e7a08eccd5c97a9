// [fill]: how a screw channel without a hopper (a periodic section, a closed screw) is filled at
// the start: at random without overlap (particles.count, up to about 0.24 of the channel), or on a
// lattice clipped to the channel, to a degree of fill of its dense packing, a packing fraction or
// a count, then settled under gravity with the screw at rest (dem/sources/channel_packing.hpp).
#include <fmt/format.h>
#include <fmt/ranges.h>

#include "app/config/case.hpp"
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
  if (c.declared("fill") && !(screw && !hopper))
    errors.push_back(fmt::format(
        "{}: [fill] fills a screw channel without a hopper ([screw] with [periodic] or a closed "
        "[discharge]); this case {}",
        c.where("fill"), screw ? "has a [hopper]" : "has no [screw]"));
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
          "The initial fill of a screw channel without a hopper (a [periodic] section or a "
          "closed screw). method = \"random\" places particles.count pellets at random without "
          "overlap (it stops near 0.24 of the seed's channel); \"lattice\" places them on a "
          "face-centred cubic lattice of touching pellets clipped to the channel, lowest sites "
          "first, then "
          "settles them under gravity with the screw at rest before t = 0. The lattice's "
          "target is fill.degree_of_fill, fill.packing_fraction or particles.count (one of "
          "them). The summary reports the packing reached and the time the fill took.",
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

}  // namespace fz::coupling
