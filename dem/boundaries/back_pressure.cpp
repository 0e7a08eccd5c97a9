// The back-pressure zone at the end of the DEM domain (back_pressure.hpp): selection of the
// pellets in the zone, the linear pressure ramp, and the exact sharing of -P*A among them.
#include "dem/boundaries/back_pressure.hpp"

#include <algorithm>
#include <numbers>
#include <cmath>
#include <stdexcept>
#include <string>

namespace fz::dem {

namespace {

void require(bool ok, const char* what, const char* range, Real value) {
  if (!ok)
    throw std::invalid_argument(std::string("back pressure: ") + what + " = " +
                                std::to_string(value) + " must be " + range);
}

}  // namespace

Real screw_channel_area(Real barrel_radius, Real root_radius, Real axial_flight_thickness,
                        int flights, Real lead) {
  require(barrel_radius > root_radius && root_radius >= 0, "root radius", "in [0, barrel radius)",
          root_radius);
  require(lead > 0, "lead", "> 0", lead);
  const Real blocked = flights * axial_flight_thickness / lead;
  require(blocked >= 0 && blocked < 1, "flights x axial flight thickness / lead", "in [0, 1)",
          blocked);
  return M_PI * (barrel_radius * barrel_radius - root_radius * root_radius) * (1 - blocked);
}

BackPressureZone::BackPressureZone(const BackPressureParams& params, Real start_time)
    : params_(params), ramp_from_(0), ramp_start_(start_time) {
  require(std::isfinite(params.pressure) && params.pressure >= 0, "pressure [Pa]", ">= 0",
          params.pressure);
  require(std::isfinite(params.zone_length) && params.zone_length > 0, "zone_length [m]", "> 0",
          params.zone_length);
  require(std::isfinite(params.area) && params.area > 0, "area [m^2]", "> 0", params.area);
  require(std::isfinite(params.ramp_time) && params.ramp_time >= 0, "ramp_time [s]", ">= 0",
          params.ramp_time);
  require(std::isfinite(params.x_end), "x_end [m]", "finite", params.x_end);
  last_.time = start_time;
}

Real BackPressureZone::pressure_at(Real time) const {
  if (params_.ramp_time <= 0 || time >= ramp_start_ + params_.ramp_time) return params_.pressure;
  const Real s = std::max<Real>(0, (time - ramp_start_) / params_.ramp_time);
  return ramp_from_ + s * (params_.pressure - ramp_from_);
}

void BackPressureZone::set_pressure(Real pressure, Real time) {
  require(std::isfinite(pressure) && pressure >= 0, "pressure [Pa]", ">= 0", pressure);
  ramp_from_ = pressure_at(time);
  ramp_start_ = time;
  params_.pressure = pressure;
}

void BackPressureZone::apply(Particles& p, Real time) {
  const Real x_lo = params_.x_end - params_.zone_length, x_hi = params_.x_end;
  const bool by_area = params_.share == BackPressureParams::Share::projected_area;
  // Pass 1: who is in the zone, and the sum of their weights.
  std::size_t n = 0;
  Real weight_sum = 0, r2_sum = 0;
  const std::size_t count = p.size();
  for (std::size_t i = 0; i < count; ++i) {
    const Real x = p.x[i].x();
    if (x < x_lo || x > x_hi) continue;
    ++n;
    r2_sum += p.radius[i] * p.radius[i];
    weight_sum += by_area ? p.radius[i] * p.radius[i] : 1;
  }
  const Real pressure = pressure_at(time);
  constexpr Real kHexDiscs = 0.9068996821171089;  // pi / (2 sqrt 3)
  const Real coverage = std::min<Real>(1, std::numbers::pi * r2_sum / (kHexDiscs * params_.area));
  last_ = {time, pressure, n, 0, coverage};
  if (n == 0 || pressure == 0) return;
  const Real total = -pressure * params_.area * coverage;  // [N], along -x
  // Pass 2: the shares. Accumulate what was applied to report the exact sum.
  Real applied = 0;
  for (std::size_t i = 0; i < count; ++i) {
    const Real x = p.x[i].x();
    if (x < x_lo || x > x_hi) continue;
    const Real w = by_area ? p.radius[i] * p.radius[i] : 1;
    const Real fx = total * (w / weight_sum);
    p.f[i].x() += fx;
    applied += fx;
  }
  last_.applied_force = applied;
}

System::ForceField as_force_field(std::shared_ptr<BackPressureZone> zone) {
  if (!zone) throw std::invalid_argument("back pressure: as_force_field needs a zone");
  return [zone](Particles& p, Real time) { zone->apply(p, time); };
}

}  // namespace fz::dem
