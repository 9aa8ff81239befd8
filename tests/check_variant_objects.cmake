# ctest script (tests/CMakeLists.txt): each precompiled kernel variant of azimuth::compiled is one
# relocatable object whose only global symbol is its entry, azimuth_vpm_variant_<isa>, and which
# runs nothing at load time (no static constructors): no inline function compiled for one
# instruction set can serve another, and a variant the CPU lacks is never entered.
# -DNM=... -DREADELF=... -DOBJECTS=<a.o;b.o> -DISAS=<baseline;avx2> [-DSANITIZED=ON: the
# sanitizers' own module constructors (registration of instrumented globals) are allowed]
list(LENGTH OBJECTS n)
math(EXPR last "${n} - 1")
foreach(i RANGE ${last})
  list(GET OBJECTS ${i} obj)
  list(GET ISAS ${i} isa)
  execute_process(COMMAND ${NM} -g --defined-only ${obj} OUTPUT_VARIABLE syms RESULT_VARIABLE rc)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "nm failed on ${obj}")
  endif()
  string(REGEX MATCHALL "[^\n]+" lines "${syms}")
  list(LENGTH lines count)
  if(NOT count EQUAL 1 OR NOT syms MATCHES " T azimuth_vpm_variant_${isa}\n")
    message(FATAL_ERROR "${obj}: expected one global symbol, azimuth_vpm_variant_${isa}; got:\n${syms}")
  endif()
  execute_process(COMMAND ${READELF} -SW ${obj} OUTPUT_VARIABLE sections RESULT_VARIABLE rc)
  if(NOT rc EQUAL 0 OR (NOT SANITIZED AND sections MATCHES "init_array|\\.ctors"))
    message(FATAL_ERROR "${obj}: static constructors (init_array / ctors sections)")
  endif()
  message(STATUS "${obj}: one global symbol (azimuth_vpm_variant_${isa}), no constructors")
endforeach()
