// The registration table of contact laws and the time-step numbers derived from them.
#include "dem/contact/contact_law.hpp"

#include <array>
#include <cmath>
#include <numbers>

namespace fz::dem {

namespace {
ContactLaw make_walton_braun(const ContactInputs& in) {
  WaltonBraun law;
  law.p.k1 = in.stiffness;
  law.p.k2 = in.stiffness / (in.restitution * in.restitution);  // seed eq 2: e = sqrt(k1/k2)
  law.p.k_o = in.tangential_ratio * in.stiffness;
  law.p.gamma = in.gamma;
  return law;
}
ContactLaw make_linear(const ContactInputs& in) {
  LinearSpringDashpot law;
  law.p.k = in.stiffness;
  law.p.beta = LinearSpringDashpot::beta_from_restitution(in.restitution);
  law.p.k_t = in.tangential_ratio * in.stiffness;
  return law;
}
constexpr std::array<LawEntry, 2> table{{
    {"walton_braun",
     "Walton–Braun hysteretic normal spring (k1 loading, k2 = k1/e^2 unloading) with Walton's "
     "history-dependent tangential force (seed eqs 1-10)",
     &make_walton_braun},
    {"linear",
     "linear spring-dashpot with a Coulomb-capped tangential spring (LIGGGHTS hooke/stiffness + "
     "tangential history)",
     &make_linear},
}};
}  // namespace

std::span<const LawEntry> law_table() { return table; }

const LawEntry* find_law(std::string_view name) {
  for (const auto& e : table)
    if (e.name == name) return &e;
  return nullptr;
}

Real stiff_contact_time(const ContactLaw& law, Real m_eff) {
  const Real k = std::visit([](const auto& l) { return l.stiffest(); }, law);
  return std::numbers::pi * std::sqrt(m_eff / k);
}

Real stable_time_step(const ContactLaw& law, Real m_eff) {
  const Real k = std::visit([](const auto& l) { return l.stiffest(); }, law);
  return 2.0 * std::sqrt(m_eff / k);
}

}  // namespace fz::dem
