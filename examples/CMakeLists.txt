# Example drivers. Built as build/examples/<name> by the top-level build; `cmake --install`
# puts them in <prefix>/bin, the data in <prefix>/share/azimuth/data (top-level CMakeLists) and
# the shipped rotor cases in <prefix>/share/azimuth/cases. Command lines are parsed by CLI11
# (Debian libcli11-dev); the rotor and beam drivers read TOML with toml++ (libtomlplusplus-dev)
# and are skipped without it.
find_package(CLI11 CONFIG REQUIRED)
set(azimuth_drivers harris vortex_ring wing hover)
if(tomlplusplus_FOUND)
  list(APPEND azimuth_drivers rotor beam)
else()
  message(STATUS "azimuth: toml++ not found, the rotor and beam drivers are not built")
endif()
# Installed drivers find the data relative to their own location (relocatable prefix); run from
# the build tree they fall back to the source tree's data/ (azimuth_examples/data_dir.hpp).
file(RELATIVE_PATH azimuth_data_relative ${CMAKE_INSTALL_FULL_BINDIR}
     ${CMAKE_INSTALL_FULL_DATADIR}/azimuth/data)
# What every driver gets (and the precompiled header below, whose flags must be the drivers').
function(azimuth_driver_setup target)
  # the Hodges beam compiled once, for this ISA (top-level CMakeLists.txt)
  target_link_libraries(${target} PRIVATE azimuth::openmp azimuth_examples_common
                        azimuth::beam_native azimuth_warnings azimuth_native_examples CLI11::CLI11)
  if(tomlplusplus_FOUND)
    target_link_libraries(${target} PRIVATE tomlplusplus::tomlplusplus)
  endif()
  if(AZIMUTH_SMOKE_EXAMPLES)
    target_compile_options(${target} PRIVATE -O1)
  endif()
  target_compile_definitions(${target} PRIVATE
    AZIMUTH_SOURCE_DATA_DIR="${PROJECT_SOURCE_DIR}/data"
    AZIMUTH_INSTALL_DATA_RELATIVE="${azimuth_data_relative}")
endfunction()
# The drivers' precompiled header: CLI11 and the library's third-party headers (top-level
# CMakeLists.txt, azimuth_precompile_third_party), parsed once for the six drivers.
add_library(azimuth_driver_pch OBJECT common/pch_host.cpp)
azimuth_driver_setup(azimuth_driver_pch)
set(azimuth_drivers_native OFF)
if(AZIMUTH_NATIVE AND AZIMUTH_NATIVE_EXAMPLES)
  set(azimuth_drivers_native ON)
endif()
azimuth_precompile_third_party(azimuth_driver_pch ${azimuth_drivers_native} <CLI/CLI.hpp>)
foreach(name IN LISTS azimuth_drivers)
  add_executable(${name} ${name}/main.cpp)
  azimuth_driver_setup(${name})
  target_precompile_headers(${name} REUSE_FROM azimuth_driver_pch)
  set_target_properties(${name} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
endforeach()
if(TARGET rotor)
  install(DIRECTORY rotor/cases/ DESTINATION ${CMAKE_INSTALL_DATADIR}/azimuth/cases)
endif()
install(TARGETS ${azimuth_drivers} RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})

# The drivers also run as smoke tests (short runs, exit status checked).
if(AZIMUTH_BUILD_TESTS)
  if(TARGET harris)
    add_test(NAME example_harris COMMAND harris --case collective:3 --case advance:7
                                        --csv ${CMAKE_CURRENT_BINARY_DIR}/harris_smoke.csv)
    # the free wake with the smooth-start options, two revolutions at 30 deg per step (a run
    # that stops unconverged exits 3: the table is what is checked)
    add_test(NAME example_harris_vpm
             COMMAND harris --wake vpm --case collective:4 --revs 2 --deg-per-step 30
                     --stations 8 --density-ramp-revs 0.5 --wake-start-step 2
                     --inboard-cutoff 0.4 --inboard-cutoff-revs 1
                     --csv ${CMAKE_CURRENT_BINARY_DIR}/harris_vpm_smoke.csv)
    set_tests_properties(example_harris_vpm PROPERTIES
      PASS_REGULAR_EXPRESSION "collective  4 0\\.0806 .* 2 NO")
    add_test(NAME example_harris_beam
             COMMAND harris --blade beam --case collective:3 --trim none --stations 12
                     --beam-elements 8 --csv ${CMAKE_CURRENT_BINARY_DIR}/harris_beam_smoke.csv)
    # elastic blades with the free wake: two revolutions at 30 deg per step, 8 strips, 6 elements
    # (unconverged after two revolutions: exit 3; the result line is what is checked)
    add_test(NAME example_harris_beam_vpm
             COMMAND harris --blade beam --wake vpm --case collective:4 --revs 2 --deg-per-step 30
                     --stations 8 --beam-elements 6 --beam-stiffness-scale 100
                     --csv ${CMAKE_CURRENT_BINARY_DIR}/harris_beam_vpm_smoke.csv)
    set_tests_properties(example_harris_beam_vpm PROPERTIES
      PASS_REGULAR_EXPRESSION "elastic hinged blades.*wake vpm.*collective  4 0\\.0806 .* 2 NO")
    # every blade flies every wake, the beam with double-precision particles too (one revolution:
    # unconverged, exit 3; the result line is what is checked)
    add_test(NAME example_harris_beam_vpm_double
             COMMAND harris --blade beam --wake vpm --vpm-double --case collective:4 --revs 1
                     --deg-per-step 30 --stations 8 --beam-elements 6 --beam-stiffness-scale 100)
    set_tests_properties(example_harris_beam_vpm_double PROPERTIES
      PASS_REGULAR_EXPRESSION "elastic hinged blades.*wake vpm.*collective  4 0\\.0806 .* 1 NO")
    # a test point is SWEEP:N with N whole: collective:1.5 and collective:1abc are errors
    add_test(NAME example_harris_bad_case COMMAND harris --case collective:1.5)
    set_tests_properties(example_harris_bad_case PROPERTIES
      PASS_REGULAR_EXPRESSION "--case: takes SWEEP:N with N a whole number")
    add_test(NAME example_harris_bad_case2 COMMAND harris --case collective:1abc)
    set_tests_properties(example_harris_bad_case2 PROPERTIES
      PASS_REGULAR_EXPRESSION "--case: takes SWEEP:N with N a whole number")
    add_test(NAME example_harris_bad_option COMMAND harris --wake nonsense)
    set_tests_properties(example_harris_bad_option PROPERTIES WILL_FAIL TRUE)
  endif()
  if(TARGET wing)
    add_test(NAME example_wing COMMAND wing --aspect-ratio 6 --stations 16 --chords 4
                                      --csv ${CMAKE_CURRENT_BINARY_DIR}/wing_smoke.csv)
    set_tests_properties(example_wing PROPERTIES PASS_REGULAR_EXPRESSION "CL 0\\.[34][0-9]* CDi")
    add_test(NAME example_wing_bad_option COMMAND wing --planform round)
    set_tests_properties(example_wing_bad_option PROPERTIES WILL_FAIL TRUE)
  endif()
  if(TARGET vortex_ring)
    add_test(NAME example_vortex_ring
             COMMAND vortex_ring --steps 50 --evaluator tree --tree-from 0 --csv ${CMAKE_CURRENT_BINARY_DIR}/vortex_ring_smoke.csv)
    add_test(NAME example_vortex_ring_bad_option COMMAND vortex_ring --kernel nonsense)
    set_tests_properties(example_vortex_ring_bad_option PROPERTIES WILL_FAIL TRUE)
  endif()
  if(TARGET rotor)
    # every shipped case runs to convergence (exit status 0) and prints its result line
    file(GLOB azimuth_rotor_cases CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/rotor/cases/*.toml)
    foreach(case IN LISTS azimuth_rotor_cases)
      get_filename_component(stem ${case} NAME_WE)
      add_test(NAME example_rotor_${stem}
               COMMAND rotor ${case} --csv ${CMAKE_CURRENT_BINARY_DIR}/rotor_${stem}.csv)
      set_tests_properties(example_rotor_${stem} PROPERTIES
        PASS_REGULAR_EXPRESSION "CT [^ ]+ CQ [^ ]+ CT/sigma [^ ]+ FM [^ ]+ beta0 [^ ]+ a1 [^ ]+ b1 [^ ]+ converged yes")
    endforeach()
    # a malformed case: one error naming the file, the line and the key; no CSV written
    add_test(NAME example_rotor_bad_case
             COMMAND ${CMAKE_COMMAND} -DROTOR=$<TARGET_FILE:rotor>
                     -DCASE=${PROJECT_SOURCE_DIR}/tests/data/cases/unknown_key.toml
                     -DCSV=${CMAKE_CURRENT_BINARY_DIR}/rotor_bad_case.csv
                     "-DEXPECT=unknown_key.toml:[0-9]+: rotor.radiuss: unknown key"
                     -P ${CMAKE_CURRENT_SOURCE_DIR}/rotor/check_bad_case.cmake)
    # a run that blows up: rows already finished stay valid, nothing beyond them
    add_test(NAME example_rotor_diverging_run
             COMMAND ${CMAKE_COMMAND} -DROTOR=$<TARGET_FILE:rotor>
                     -DCASE=${CMAKE_CURRENT_SOURCE_DIR}/rotor/cases/caradonna_tung_hover.toml
                     "-DSETS=--set hub.lag=free --set mass.mass_per_length=2.0"
                     -DCSV=${CMAKE_CURRENT_BINARY_DIR}/rotor_diverging.csv
                     -P ${CMAKE_CURRENT_SOURCE_DIR}/rotor/check_diverging_run.cmake)
    # the free vortex particle wake from the same case file, two coarse revolutions (a smoke
    # test of the composition: the free wake's physics is tested in tests/test_free_wake_*)
    add_test(NAME example_rotor_vpm
             COMMAND rotor ${CMAKE_CURRENT_SOURCE_DIR}/rotor/cases/caradonna_tung_hover.toml
                     --set wake.model=vpm --set rotor.stations=8
                     --set numerics.steps_per_revolution=24 --set numerics.max_revolutions=2
                     --set wake.particles_per_step=1)
    set_tests_properties(example_rotor_vpm PROPERTIES
      PASS_REGULAR_EXPRESSION "wake vpm.*CT 0\\.00[0-9]+ CQ [^ ]+ CT/sigma [^ ]+ FM")
    add_test(NAME example_rotor_bad_set
             COMMAND rotor ${CMAKE_CURRENT_SOURCE_DIR}/rotor/cases/caradonna_tung_hover.toml
                     --set controls.collective_deg=high)
    set_tests_properties(example_rotor_bad_set PROPERTIES
      PASS_REGULAR_EXPRESSION "--set controls.collective_deg=high.*expected a number")
  endif()
  if(TARGET beam)
    add_test(NAME example_beam
             COMMAND beam ${CMAKE_CURRENT_SOURCE_DIR}/beam/cases/b_rollup.toml
                     --csv ${CMAKE_CURRENT_BINARY_DIR}/beam_smoke.csv
                     --vtk ${CMAKE_CURRENT_BINARY_DIR}/beam_smoke_vtk)
    add_test(NAME example_beam_bad_case
             COMMAND beam ${PROJECT_SOURCE_DIR}/tests/data/beam/unknown_key.toml)
    set_tests_properties(example_beam_bad_case PROPERTIES WILL_FAIL TRUE)
  endif()
  if(TARGET beam)
    # an output that is the input case is refused (exit 1) and the case left as it was
    configure_file(${CMAKE_CURRENT_SOURCE_DIR}/beam/cases/a_elastica.toml
                   ${CMAKE_CURRENT_BINARY_DIR}/beam_own_output.toml COPYONLY)
    add_test(NAME example_beam_output_is_input
             COMMAND ${CMAKE_COMMAND}
                     "-DCOMMAND=$<TARGET_FILE:beam>;${CMAKE_CURRENT_BINARY_DIR}/beam_own_output.toml;--csv;${CMAKE_CURRENT_BINARY_DIR}/./beam_own_output.toml"
                     -DSTATUS=1 -DEXPECT=refusing\ to\ overwrite
                     -DFILE=${CMAKE_CURRENT_BINARY_DIR}/beam_own_output.toml
                     -P ${CMAKE_CURRENT_SOURCE_DIR}/check_exit_status.cmake)
  endif()
  if(TARGET rotor)
    # the rotor driver too: --csv or --restart naming the case file is refused, the case intact
    configure_file(${CMAKE_CURRENT_SOURCE_DIR}/rotor/cases/harris_collective4.toml
                   ${CMAKE_CURRENT_BINARY_DIR}/rotor_own_output.toml COPYONLY)
    foreach(option IN ITEMS --csv --restart)
      add_test(NAME example_rotor_output_is_input${option}
               COMMAND ${CMAKE_COMMAND}
                       "-DCOMMAND=$<TARGET_FILE:rotor>;${CMAKE_CURRENT_BINARY_DIR}/rotor_own_output.toml;--data;${PROJECT_SOURCE_DIR}/data;${option};${CMAKE_CURRENT_BINARY_DIR}/./rotor_own_output.toml"
                       -DSTATUS=1 -DEXPECT=refusing\ to\ overwrite
                       -DFILE=${CMAKE_CURRENT_BINARY_DIR}/rotor_own_output.toml
                       -P ${CMAKE_CURRENT_SOURCE_DIR}/check_exit_status.cmake)
    endforeach()
  endif()
  if(TARGET rotor)
    # restart files: two revolutions written, resumed, and refused by another case
    set(azimuth_restart_case ${CMAKE_CURRENT_SOURCE_DIR}/rotor/cases/harris_collective4.toml)
    set(azimuth_restart_file ${CMAKE_CURRENT_BINARY_DIR}/rotor_restart.rst)
    add_test(NAME example_rotor_restart_write
             COMMAND ${CMAKE_COMMAND}
                     "-DCOMMAND=$<TARGET_FILE:rotor>;${azimuth_restart_case};--set;trim.target=none;--set;numerics.max_revolutions=2;--restart;${azimuth_restart_file}"
                     -DSTATUS=3 -DEXPECT=state\ written\ to
                     -P ${CMAKE_CURRENT_SOURCE_DIR}/check_exit_status.cmake)
    set_tests_properties(example_rotor_restart_write PROPERTIES FIXTURES_SETUP rotor_restart)
    add_test(NAME example_rotor_restart_resume
             COMMAND ${CMAKE_COMMAND}
                     "-DCOMMAND=$<TARGET_FILE:rotor>;${azimuth_restart_case};--set;trim.target=thrust;--from;${azimuth_restart_file}"
                     -DSTATUS=0 -DEXPECT=from\ .*rotor_restart.rst.*converged\ yes
                     -P ${CMAKE_CURRENT_SOURCE_DIR}/check_exit_status.cmake)
    add_test(NAME example_rotor_restart_refused
             COMMAND ${CMAKE_COMMAND}
                     "-DCOMMAND=$<TARGET_FILE:rotor>;${azimuth_restart_case};--set;wake.model=uniform;--from;${azimuth_restart_file}"
                     -DSTATUS=1 -DEXPECT=written\ by\ another\ case:\ wake.model
                     -P ${CMAKE_CURRENT_SOURCE_DIR}/check_exit_status.cmake)
    set_tests_properties(example_rotor_restart_resume example_rotor_restart_refused PROPERTIES
                         FIXTURES_REQUIRED rotor_restart)
  endif()
  # Command-line errors exit with status 2 (azimuth_examples/cli_exit.hpp), --help with 0.
  set(azimuth_cli_checks)
  if(TARGET beam)
    list(APPEND azimuth_cli_checks "beam|--no-such-option"
         "beam|${CMAKE_CURRENT_SOURCE_DIR}/beam/cases/a_elastica.toml|extra"
         "beam|--csv" "beam")
  endif()
  if(TARGET wing)
    list(APPEND azimuth_cli_checks "wing|--planform|round" "wing|--aspect-ratio|x")
  endif()
  if(TARGET vortex_ring)
    list(APPEND azimuth_cli_checks "vortex_ring|--kernel|nonsense" "vortex_ring|--particles|0")
  endif()
  if(TARGET hover)
    list(APPEND azimuth_cli_checks "hover|--deg-per-step|7" "hover|--no-such-option")
  endif()
  if(TARGET harris)
    list(APPEND azimuth_cli_checks "harris|--wake|nonsense" "harris|--case|collective:1.5"
         "harris|--case|collective:1abc" "harris|--deg-per-step|nan|--wake|vpm"
         "harris|--beam-stiffness-scale|0" "harris|--revs|0")
  endif()
  if(TARGET rotor)
    list(APPEND azimuth_cli_checks "rotor" "rotor|--no-such-option"
         "rotor|${CMAKE_CURRENT_SOURCE_DIR}/rotor/cases/harris_collective4.toml|extra")
  endif()
  set(azimuth_cli_index 0)
  foreach(check IN LISTS azimuth_cli_checks)
    string(REPLACE "|" ";" args "${check}")
    list(POP_FRONT args driver)
    math(EXPR azimuth_cli_index "${azimuth_cli_index} + 1")
    add_test(NAME example_${driver}_usage_${azimuth_cli_index}
             COMMAND ${CMAKE_COMMAND} "-DCOMMAND=$<TARGET_FILE:${driver}>;${args}" -DSTATUS=2
                     -P ${CMAKE_CURRENT_SOURCE_DIR}/check_exit_status.cmake)
  endforeach()
  foreach(driver IN ITEMS beam wing vortex_ring hover harris rotor)
    if(TARGET ${driver})
      add_test(NAME example_${driver}_help
               COMMAND ${CMAKE_COMMAND} "-DCOMMAND=$<TARGET_FILE:${driver}>;--help" -DSTATUS=0
                       -DEXPECT=Usage -P ${CMAKE_CURRENT_SOURCE_DIR}/check_exit_status.cmake)
    endif()
  endforeach()
endif()
