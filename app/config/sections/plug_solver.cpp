// [plug_solver]: CVODE settings for the pressure profile and the tolerance of the end-pressure
// root finding.
#include "app/config/schema.hpp"

namespace fz::coupling {

SectionSpec plug_solver_section() {
  return {
      .name = "plug_solver",
      .optional = true,
      .doc = "Numerical settings of the solid-plug solution (CVODE, GSL).",
      .keys =
          {
              {"plug_solver.method", ValueType::String, "-", std::string("adams"),
               Range::one_of({"adams", "bdf"}), "CVODE linear multistep method."},
              {"plug_solver.rel_tol", ValueType::Real, "", 1e-10, Range::open_closed(0, 1e-2),
               "CVODE relative tolerance."},
              {"plug_solver.abs_tol", ValueType::Real, "", 1e-12, Range::open_closed(0, 1),
               "CVODE absolute tolerance, in state units (ln P is dimensionless)."},
              {"plug_solver.max_steps", ValueType::Integer, "", std::int64_t{100000},
               Range::closed(1, 1e8), "CVODE steps allowed between output points."},
              {"plug_solver.max_step", ValueType::Real, "m", 0.0, Range::closed(0, 1e3),
               "Largest CVODE step; 0 = unlimited."},
              {"plug_solver.mass_flow_rel_tol", ValueType::Real, "", 1e-12,
               Range{Bound{0, false}, Bound{1e-2, false}, {}},
               "End-pressure mode: relative tolerance on the mass flow G."},
          },
  };
}

}  // namespace fz::coupling
