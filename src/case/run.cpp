// The case layer's runner compiled once (AZIMUTH_CASE_SEPARATE_COMPILATION, detail/config.hpp):
// run_rotor_case with its six solver stacks, for every program that links azimuth::compiled.
#define AZIMUTH_CASE_IMPLEMENTATION
#include "azimuth/case/run.hpp"
