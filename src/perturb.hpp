// `wheelset-kin perturb`: writes a profile as the measuring-instrument simulator
// (wheelset/profile/instrument.hpp) records it: noise, resampling, lateral offset, rotation.
#pragma once

namespace wheelset::cli {

// argv[0] is "perturb". Returns the exit code (0 done, 1 input error, 2 usage error).
int run_perturb(int argc, char** argv);

}  // namespace wheelset::cli
