// [neighbours]: the cell list and Verlet list parameters of the neighbour search.
#include "app/config/schema.hpp"

namespace fz::coupling {

SectionSpec neighbours_section() {
  return {
      .name = "neighbours",
      .doc = "Neighbour search: Verlet skin and cell size.",
      .keys =
          {
              {"neighbours.skin", ValueType::Real, "", 0.3, Range::open_closed(0, 2),
               "Verlet skin as a fraction of the largest particle diameter; lists are rebuilt when "
               "a particle has moved more than half the skin."},
              {"neighbours.cell_size_factor", ValueType::Real, "", 1.0, Range::closed(1, 4),
               "Cell edge over (largest diameter + skin)."},
          },
  };
}

}  // namespace fz::coupling
