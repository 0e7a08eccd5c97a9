// [initial]: the pellets at the start read from a file another code (or feedzone export) wrote,
// in place of the random insertion or the channel fill; the case's own walls are kept.
#include <fmt/format.h>

#include "app/config/case.hpp"
#include "app/config/schema.hpp"

namespace fz::coupling {

SectionSpec initial_section() {
  return {
      .name = "initial",
      .optional = true,
      .doc =
          "The initial pellets from a file: a LIGGGHTS data file (atom_style granular, as "
          "read_data takes it) or a CSV with the columns id, x, y, z, vx, vy, vz, wx, wy, wz, "
          "d, rho (SI). They replace [insert] and the channel fill (particles.count is then "
          "not given, except as a hopper's feed); a pellet inside a wall or overlapping "
          "another by more than initial.overlap_tolerance is refused, naming its line.",
      .keys =
          {
              {"initial.file", ValueType::String, "-", std::nullopt, Range::any(),
               "The pellet file, relative to the case file's folder (or absolute)."},
              {"initial.format", ValueType::String, "-", std::nullopt,
               Range::one_of({"liggghts", "csv"}), "Its format."},
              {"initial.overlap_tolerance", ValueType::Real, "", 0.02, Range::closed(0, 0.5),
               "Largest overlap accepted between two pellets or a pellet and a wall, as a "
               "fraction of the pellet's radius."},
          },
  };
}

}  // namespace fz::coupling
