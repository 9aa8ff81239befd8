// The rotor case reader compiled once (AZIMUTH_CASE_READER_SEPARATE_COMPILATION,
// detail/config.hpp): io::read_rotor_case with toml++, for every program that links
// azimuth::compiled.
#define AZIMUTH_CASE_READER_IMPLEMENTATION
#include "azimuth/io/rotor_case_reader.hpp"
