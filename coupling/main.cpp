// The feedzone executable: everything lives in fz_coupling; see coupling/cli/cli.hpp.
#include "coupling/cli/cli.hpp"

int main(int argc, char** argv) { return fz::coupling::run_cli(argc, argv); }
