// Builds the drivers' precompiled header (examples/CMakeLists.txt, azimuth_driver_pch); no code.
