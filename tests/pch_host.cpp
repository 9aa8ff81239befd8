// Builds the tests' precompiled header (tests/CMakeLists.txt, azimuth_test_pch); no code.
