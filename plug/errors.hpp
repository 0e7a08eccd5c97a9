// Error types of the plug model: InputError for inputs outside the theory's domain (the message
// names the input and the violated limit; the command maps it to exit code 2), SolverError for a
// numerical failure (carries CVODE's or GSL's flag and the axial position reached).
#pragma once

#include <stdexcept>
#include <string>

namespace fz::plug {

// An input (or a combination of inputs) that the model refuses; what() names input and limit.
class InputError : public std::invalid_argument {
 public:
  explicit InputError(const std::string& message) : std::invalid_argument(message) {}
};

// A solver failure: `flag` is the library's return code, `position` the axial position [m]
// reached when it failed (NaN-free: the last successful position).
class SolverError : public std::runtime_error {
 public:
  SolverError(const std::string& message, int flag, double position)
      : std::runtime_error(message), flag_(flag), position_(position) {}
  int flag() const noexcept { return flag_; }
  double position() const noexcept { return position_; }

 private:
  int flag_;
  double position_;
};

}  // namespace fz::plug
