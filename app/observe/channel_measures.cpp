// The feed section's engineering figures over the averaging window (what each is:
// channel_measures.hpp; the formulas: hold_up.hpp, conveying_angle.hpp).
#include "app/observe/channel_measures.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

#include "app/config/case_config.hpp"
#include "plug/channel_geometry.hpp"
#include "plug/darnell_mol.hpp"
#include "plug/errors.hpp"

namespace fz::coupling {

namespace {
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kDeg = 180 / std::numbers::pi;
}  // namespace

double darnell_mol_angle(const CaseConfig& k, std::string& why) {
  const BarrelConfig& b = k.barrel.value();
  const ScrewConfig& sc = k.screw.value();
  // The plug model's flight width is normal to the flight at the barrel: e = a cos(phi_b).
  const double phi_b = std::atan(sc.lead / (std::numbers::pi * b.diameter));
  const double e = k.axial_flight_thickness() * std::cos(phi_b);
  const auto cs = fz::plug::cross_section(b.diameter, sc.channel_depth, sc.lead, e, sc.flights,
                                          fz::plug::FlowArea::channel);
  try {
    const auto c = fz::plug::darnell_mol_coefficients(cs, b.friction, sc.friction);
    return fz::plug::open_discharge_angle(c, b.friction);
  } catch (const std::exception& ex) {
    why = ex.what();
    return kNaN;
  }
}

ChannelMeasures::ChannelMeasures(const CaseConfig& k, const fz::dem::HelicalFrame& frame,
                                 const fz::dem::ChannelProfile& per_turn)
    : barrel_diameter_(2 * frame.barrel_radius()),
      hold_up_(frame.barrel_radius(), frame.x0(), frame.x1(), per_turn.bins()),
      angle_(frame.barrel_radius(), frame.lead(), frame.x0(), frame.x1()) {
  // Turn k: the channel whose centre line runs over s in [s_lo, s_hi), i.e. axially from
  // x0 + b s_lo to x0 + b s_hi, clipped to the flights. The end bins whose centre line lies
  // outside the flights (the channel's half beside the flights' start or end, W/2 wide) span
  // the channel they hold: [x0, x0 + b s_hi + W/2] and [x0 + b s_lo - W/2, x1].
  const auto d = per_turn.result();
  const auto& lo = d.column("s_lo").values;
  const auto& hi = d.column("s_hi").values;
  const double half_w = 0.5 * frame.channel_width();
  for (std::size_t j = 0; j < lo.size(); ++j) {
    const double c0 = frame.axial_at_s(lo[j]), c1 = frame.axial_at_s(hi[j]);
    double a = std::clamp(c0, frame.x0(), frame.x1());
    double z = std::clamp(c1, frame.x0(), frame.x1());
    if (c1 <= frame.x0()) z = std::min(frame.x1(), c1 + half_w);
    if (c0 >= frame.x1()) a = std::max(frame.x0(), c0 - half_w);
    turn_start_LD_.push_back(a / barrel_diameter_);
    turn_end_LD_.push_back(z / barrel_diameter_);
  }
  turn_volume_.assign(per_turn.bin_volume().begin(), per_turn.bin_volume().end());
  darnell_mol_ = darnell_mol_angle(k, darnell_mol_why_);
}

void ChannelMeasures::observe(const fz::dem::Particles& p, double omega,
                              std::span<const double> packing_by_turn) {
  hold_up_.observe(p.x, p.mass, packing_by_turn);
  angle_.observe(p.x, p.v, p.mass, omega);
}

void ChannelMeasures::reset() {
  hold_up_.reset();
  angle_.reset();
}

void ChannelMeasures::summarize(Summary& s, const fz::dem::ProfileData* along, double section_x,
                                const fz::dem::Particles& p) const {
  double output = kNaN;
  const auto& j = s.json();
  if (j.contains("output") && j["output"].contains("kg_per_h") && j["output"]["kg_per_h"].is_number())
    output = j["output"]["kg_per_h"].get<double>();
  // The pellets' true density: their mass over their volume.
  double m = 0, v = 0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    m += p.mass[i];
    v += 4.0 / 3.0 * std::numbers::pi * p.radius[i] * p.radius[i] * p.radius[i];
  }
  // Packing of the along-channel bin whose centre line is nearest the flow section.
  double packing = kNaN;
  if (along && std::isfinite(section_x) && along->bins > 0) {
    const auto& xc = along->column("x_centre").values;
    const auto& pk = along->column("packing_fraction").values;
    std::size_t best = 0;
    for (std::size_t k = 1; k < xc.size(); ++k)
      if (std::abs(xc[k] - section_x) < std::abs(xc[best] - section_x)) best = k;
    packing = pk[best];
  }
  Summary h;
  h.set("observations", hold_up_.observations());
  h.set("mass_kg", hold_up_.mean_mass());
  h.set("domain_mass_kg", hold_up_.mean_domain_mass());
  h.set("mean_residence_time_s", mean_residence_time(hold_up_.mean_mass(), output));
  h.set("packing_at_section", packing);
  h.set("bulk_density_at_section_kg_per_m3", v > 0 ? packing * m / v : kNaN);
  h.set("fill_by_turn", hold_up_.mean_fill_by_turn());
  h.set("turn_start_LD", turn_start_LD_);
  h.set("turn_end_LD", turn_end_LD_);
  s.set("hold_up", h);

  const auto c = angle_.result();
  Summary a;
  a.set("angle_deg", c.angle * kDeg);
  a.set("darnell_mol_angle_deg", darnell_mol_ * kDeg);
  if (!darnell_mol_why_.empty()) a.set("darnell_mol_none", darnell_mol_why_);
  a.set("axial_velocity_m_s", c.axial);
  a.set("circumferential_velocity_m_s", c.circumferential);
  a.set("barrel_velocity_m_s", c.barrel);
  a.set("down_channel_velocity_m_s", c.down_channel);
  a.set("cross_channel_velocity_m_s", c.cross_channel);
  a.set("about", "at the barrel radius, mass-weighted over the pellets in the barrel between the "
                 "flights' ends and the window: axial and circumferential velocity lab frame, "
                 "down- and cross-channel screw frame; tan(angle) = axial / circumferential; "
                 "Darnell-Mol: open discharge, barrel.friction and screw.friction");
  s.set("conveying", a);
}

Table ChannelMeasures::by_turn_table() const {
  Table t;
  t.group = "channel/by_turn";
  std::vector<double> turn(turn_volume_.size());
  for (std::size_t k = 0; k < turn.size(); ++k) turn[k] = static_cast<double>(k + 1);
  t.columns.push_back(Column::real("turn", "1", "turn number, 1 at the flights' start (the "
                                   "packing_by_turn columns and the figures' turn k)", turn));
  t.columns.push_back(Column::real("start_LD", "1", "where the turn's channel centre line starts, "
                                   "barrel diameters from x = 0 (clipped to the flights)",
                                   turn_start_LD_));
  t.columns.push_back(Column::real("end_LD", "1", "where it ends", turn_end_LD_));
  t.columns.push_back(Column::real("channel_volume_m3", "m3",
                                   "the turn's channel volume between the flights", turn_volume_));
  t.columns.push_back(Column::real("fill", "1",
                                   "degree of fill: pellet volume / channel volume of the turn, "
                                   "mean over the window",
                                   hold_up_.mean_fill_by_turn()));
  t.text["about"] = "the screw turns of the channel, their positions and fill over the window";
  return t;
}

void ChannelMeasures::save(CheckpointMeta& m) const {
  m.arrays["obs.hold_up"] = hold_up_.save_sums();
  m.arrays["obs.conveying"] = angle_.save_sums();
}

void ChannelMeasures::restore(const CheckpointMeta& m) {
  reset();
  if (const auto it = m.arrays.find("obs.hold_up"); it != m.arrays.end())
    if (!hold_up_.load_sums(it->second)) hold_up_.reset();
  if (const auto it = m.arrays.find("obs.conveying"); it != m.arrays.end())
    if (!angle_.load_sums(it->second)) angle_.reset();
}

}  // namespace fz::coupling
