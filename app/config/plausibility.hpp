// Plausibility of a valid case: values inside their allowed ranges that are still most likely a
// unit slip (a pellet diameter of 3 "m" meant as 3 mm, a density of 0.945 "kg/m³" meant as
// g/cm³, a barrel of 50.8 "m" meant as mm). Each warning names the key, where it was given, the
// value, and the value that was probably meant. Warnings, not errors: the ranges stay what the
// schema says, and an unusual extruder stays possible.
#pragma once
#include <string>
#include <vector>

#include "app/config/case.hpp"

namespace fz::coupling {

std::vector<std::string> unit_slip_warnings(const Case& c);

}  // namespace fz::coupling
