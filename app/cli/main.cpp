// The feedzone executable: everything lives in fz_coupling; see app/cli/cli.hpp.
#include "app/cli/cli.hpp"

int main(int argc, char** argv) { return fz::coupling::run_cli(argc, argv); }
