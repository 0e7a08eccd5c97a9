// Net mass beyond a cross-section, for the output rate.
#include "dem/observers/section_flow.hpp"

namespace fz::dem {

SectionReading SectionFlow::read(const System& sys) const {
  const auto& p = sys.particles();
  SectionReading r;
  r.time = sys.time();
  double m = 0, c = 0;
  for (std::size_t k = 0; k < p.size(); ++k)
    if (p.x[k].x() >= x_) {
      m += p.mass[k];
      c += 1;
    }
  const auto& led = sys.ledger();
  if (sys.settings().period > 0) {
    m += led.period_crossing_mass;
    c += static_cast<double>(led.period_crossings);
  } else {
    m += led.discharged_mass;
    c += static_cast<double>(led.discharged);
  }
  r.mass_beyond = m;
  r.count_beyond = c;
  return r;
}

}  // namespace fz::dem
