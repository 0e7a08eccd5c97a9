// The poured bed into summary.json (see the header).
#include "app/observe/poured_bed_summary.hpp"

#include "dem/observers/heap_profile.hpp"
#include "dem/observers/poured_bed.hpp"

namespace fz::coupling {

namespace {

// A heap on a floor with no cylinder round it (dem/observers/heap_profile.hpp).
void report_heap(const dem::System& sys, Summary& s) {
  const auto heap = dem::measure_heap(sys);
  if (!heap) return;
  Summary h;
  h.set("pellets", static_cast<std::uint64_t>(heap->pellets));
  h.set("angle_of_repose_deg", heap->angle_deg);
  h.set("angle_standard_error_deg", heap->angle_standard_error_deg);
  h.set("fitted_rings", static_cast<std::int64_t>(heap->fitted_rings));
  h.set("apex_height_m", heap->apex_height);
  h.set("toe_radius_m", heap->toe_radius);
  h.set("ring_width_m", heap->ring_width);
  h.set("ring_height_m", heap->ring_height);
  h.set("about",
        "heap on the floor about the pellets' centroid: rings one diameter wide, each ring's "
        "height the mean over sectors about 2 d long of the highest pellet top; angle of repose "
        "= atan of the least-squares slope of ring height against radius over the flank (rings "
        "outside the apex below 0.8 of its height, down to 0.2 of it or 1.5 d, whichever is "
        "higher)");
  s.set("heap", h);
}

}  // namespace

void report_poured_bed(const dem::System& sys, Summary& s) {
  const auto bed = dem::measure_poured_bed(sys);
  if (!bed) return report_heap(sys, s);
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
