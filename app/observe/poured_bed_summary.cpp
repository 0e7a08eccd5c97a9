// The poured bed into summary.json (see the header).
#include "app/observe/poured_bed_summary.hpp"

#include "dem/observers/poured_bed.hpp"

namespace fz::coupling {

void report_poured_bed(const dem::System& sys, Summary& s) {
  const auto bed = dem::measure_poured_bed(sys);
  if (!bed) return;
  Summary b;
  b.set("pellets", bed->pellets);
  b.set("surface_height_m", bed->surface_height);
  b.set("bulk_density_kg_per_m3", bed->bulk_density);
  b.set("packing_fraction", bed->packing_fraction);
  b.set("core_packing_fraction", bed->core_packing);
  b.set("surface_angle_deg", bed->surface_angle_deg);
  b.set("about",
        "pellets in the vertical cylinder on the floor; surface = mean over rings one "
        "diameter wide of the highest pellet tops per sector; bulk density = their mass / "
        "(pi R^2 surface height); core packing 3 d clear of wall, floor and surface; "
        "surface angle = least-squares slope of ring height against radius (> 0 a heap; "
        "an evenly rained bed is level)");
  s.set("bed", b);
}

}  // namespace fz::coupling
