# Unit, validation and stability tests (GoogleTest, registered with CTest by catkin).
# Labels: "unit", "validation", "stability". The default ctest run runs them all;
# `ctest -L unit` runs one group. `make tests` builds every test executable.
find_package(GTest REQUIRED)

# mps_add_test(NAME LABEL FILE... [TIMEOUT seconds] [WORKING_DIRECTORY dir])
#
# Builds the GoogleTest executable NAME from FILE..., links it with the engine and gtest_main,
# and registers it with CTest through catkin as _ctest_mps_sim_gtest_NAME with LABELS LABEL.
# TIMEOUT is CTest's per-test limit (default 120 s). Tests can find the package's files (scenes,
# test data) through the compile definition MPS_SOURCE_DIR.
#
# Example: mps_add_test(validation_hydrostatic validation test/validation/hydrostatic.cpp)
function(mps_add_test name label)
  cmake_parse_arguments(ARG "" "TIMEOUT;WORKING_DIRECTORY" "" ${ARGN})
  if(NOT ARG_UNPARSED_ARGUMENTS)
    message(FATAL_ERROR "mps_add_test(${name} ${label}): no source files")
  endif()
  if(NOT ARG_TIMEOUT)
    set(ARG_TIMEOUT 120)
  endif()
  set(sources "")
  foreach(f ${ARG_UNPARSED_ARGUMENTS})
    if(IS_ABSOLUTE "${f}")
      list(APPEND sources "${f}")
    else()
      list(APPEND sources "${PROJECT_SOURCE_DIR}/${f}")
    endif()
  endforeach()
  if(ARG_WORKING_DIRECTORY)
    catkin_add_gtest(${name} ${sources} WORKING_DIRECTORY ${ARG_WORKING_DIRECTORY})
  else()
    catkin_add_gtest(${name} ${sources})
  endif()
  if(NOT TARGET ${name})
    return()  # catkin already warned that gtest is missing
  endif()
  # catkin links GTest::gtest with the plain signature, so the plain signature is used here too.
  target_link_libraries(${name} mps_core GTest::gtest_main)
  target_compile_definitions(${name} PRIVATE MPS_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  target_compile_options(${name} PRIVATE -Wall -Wextra)
  set_tests_properties(_ctest_${PROJECT_NAME}_gtest_${name}
    PROPERTIES LABELS "${label}" TIMEOUT ${ARG_TIMEOUT})
endfunction()

# ---- unit: small, fast checks of one piece each against an independent answer ------------------
mps_add_test(unit_neighbor_search unit test/unit/neighbor_search_test.cpp TIMEOUT 60)
mps_add_test(unit_reference_density unit test/unit/reference_density_test.cpp TIMEOUT 60)
mps_add_test(unit_operators unit test/unit/operators_test.cpp TIMEOUT 60)
mps_add_test(unit_pressure_solvers unit test/unit/pressure_solvers_test.cpp TIMEOUT 60)
mps_add_test(unit_closed_domain unit test/unit/closed_domain_test.cpp TIMEOUT 60)
mps_add_test(unit_effect_registry unit test/unit/effect_registry_test.cpp TIMEOUT 60)
mps_add_test(unit_scene_errors unit test/unit/scene_errors_test.cpp TIMEOUT 60)
mps_add_test(unit_scene_overrides unit test/unit/scene_overrides_test.cpp TIMEOUT 60)
mps_add_test(unit_particles_permute unit test/unit/particles_permute_test.cpp TIMEOUT 60)
