// The contact laws the engine knows, and the one registration table from which a case picks its
// law by name. The force loop is a template over the law, chosen once at set-up.
// A new law is one header (a value type with Params, History, evaluate, stiffest) plus one row here.
#pragma once
#include <span>
#include <string_view>
#include <variant>

#include "dem/contact/linear_spring_dashpot.hpp"
#include "dem/contact/walton_braun.hpp"

namespace fz::dem {

using ContactLaw = std::variant<WaltonBraun, LinearSpringDashpot>;

// Material inputs every law is built from (the case file's [contact] section).
struct ContactInputs {
  Real stiffness = 375;        // loading stiffness k1 (or k) [N/m]
  Real restitution = 0.5;      // normal coefficient of restitution, (0, 1]
  Real tangential_ratio = 1;   // k_o / k1
  Real gamma = 1. / 3;         // Walton–Braun tangential exponent
};

struct LawEntry {
  std::string_view name;
  std::string_view doc;
  ContactLaw (*make)(const ContactInputs&);
};

std::span<const LawEntry> law_table();
const LawEntry* find_law(std::string_view name);  // nullptr if unknown

// Half-period of the stiffest branch of the law for effective mass m_eff [s]: pi sqrt(m_eff/k).
Real stiff_contact_time(const ContactLaw& law, Real m_eff);
// Explicit-integrator stability limit for one contact: 2 / omega = 2 sqrt(m_eff / k) [s].
Real stable_time_step(const ContactLaw& law, Real m_eff);

}  // namespace fz::dem
