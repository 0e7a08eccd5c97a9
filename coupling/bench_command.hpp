// `feedzone bench`: throughput benchmarks of the engine on scenes that match the LIGGGHTS decks in
// shared/bench/liggghts (see docs/performance.md). Measures, never asserts.
#pragma once
#include <string>
#include <vector>

namespace fz::coupling {

int run_bench_command(const std::vector<std::string>& args);

}  // namespace fz::coupling
