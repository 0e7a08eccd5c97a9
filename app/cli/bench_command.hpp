// `feedzone bench`: throughput benchmarks of the engine on scenes that match the benchmark's
// LIGGGHTS input decks (docs/performance.md says where they come from). Measures, never asserts.
#pragma once
#include <string>
#include <vector>

namespace fz::coupling {

int run_bench_command(const std::vector<std::string>& args);

}  // namespace fz::coupling
