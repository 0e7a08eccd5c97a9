// TEMPORARY placeholder for run_case (coupling/run_case.hpp) so that the build links; the real
// implementation replaces this file.
#include "coupling/run_case.hpp"

#include <stdexcept>

namespace fz::coupling {

int run_case(const Case&, const RunOptions&) {
  throw std::runtime_error("run: not implemented yet");
}

}  // namespace fz::coupling
