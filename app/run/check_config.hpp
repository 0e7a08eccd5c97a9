// Every check of a case that needs only the case (and the checkpoint a run starts from), run by
// `feedzone check`, `run`, `sweep` and `study` before anything is built or written: the DEM
// sections and the time step, the step count and memory, the insert region's volume fraction, the
// measuring sections inside the screw, the coupling's criteria and plug inputs, and for --from the
// checkpoint's scene and contact law. A refusal is the InputError `feedzone run` gives for it.
#pragma once
#include <filesystem>

namespace fz::coupling {

class Case;

// A case that declares none of the DEM's sections but some of the plug model's is for
// `feedzone plug` (which reads it through plug_case_from, app/config/plug_case.hpp).
bool plug_only(const Case& c);

// Throws InputError as the run would; nothing for a plug-only case. from: the --from checkpoint
// (empty: none).
void check_config(const Case& c, const std::filesystem::path& from = {});

}  // namespace fz::coupling
