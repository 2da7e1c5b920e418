# Unit, validation and stability tests (GoogleTest, registered with CTest by catkin).
# Labels: "unit", "validation", "stability", and "validation_long" (long convergence runs that
# scripts/run_tests.sh leaves out: ctest -L validation_long). The default ctest run runs them all;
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
  target_link_libraries(${name} mps_app GTest::gtest_main)
  target_compile_definitions(${name} PRIVATE MPS_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  target_compile_options(${name} PRIVATE -Wall -Wextra)
  set_tests_properties(_ctest_${PROJECT_NAME}_gtest_${name}
    PROPERTIES LABELS "${label}" TIMEOUT ${ARG_TIMEOUT})
endfunction()

# ---- unit: small, fast checks of one piece each against an independent answer ------------------
# The layers point down only (docs/architecture.md): no include of a layer above or beside.
add_test(NAME unit_layers
  COMMAND ${PYTHON_EXECUTABLE} ${PROJECT_SOURCE_DIR}/test/layers/check_layers.py ${PROJECT_SOURCE_DIR})
# The check itself fails on a tree whose core/ includes sim/.
add_test(NAME unit_layers_catches_upward
  COMMAND ${PYTHON_EXECUTABLE} ${PROJECT_SOURCE_DIR}/test/layers/check_layers.py
          ${PROJECT_SOURCE_DIR}/test/layers/upward_include)
set_tests_properties(unit_layers unit_layers_catches_upward PROPERTIES LABELS "unit" TIMEOUT 60)
set_tests_properties(unit_layers_catches_upward PROPERTIES
  PASS_REGULAR_EXPRESSION "core/upward.hpp: core/ includes mps_sim/sim/")
# docs/scene-reference.md is what `mps_run --scene-reference` prints from the key tables.
add_test(NAME unit_scene_reference
  COMMAND ${CMAKE_COMMAND} -DMPS_RUN=$<TARGET_FILE:mps_run>
          -DPAGE=${PROJECT_SOURCE_DIR}/docs/scene-reference.md
          -DOUT=${CMAKE_BINARY_DIR}/scene-reference.md
          -P ${PROJECT_SOURCE_DIR}/test/docs/check_scene_reference.cmake)
set_tests_properties(unit_scene_reference PROPERTIES LABELS "unit" TIMEOUT 60)
mps_add_test(unit_neighbor_search unit test/unit/neighbor_search_test.cpp TIMEOUT 60)
mps_add_test(unit_pair_distances unit test/unit/pair_distances_test.cpp TIMEOUT 60)
mps_add_test(unit_reference_density unit test/unit/reference_density_test.cpp TIMEOUT 60)
mps_add_test(unit_operators unit test/unit/operators_test.cpp TIMEOUT 60)
mps_add_test(unit_pressure_solvers unit test/unit/pressure_solvers_test.cpp TIMEOUT 60)
mps_add_test(unit_closed_domain unit test/unit/closed_domain_test.cpp TIMEOUT 60)
mps_add_test(unit_effect_registry unit test/unit/effect_registry_test.cpp TIMEOUT 60)
mps_add_test(unit_scene_errors unit test/unit/scene_errors_test.cpp TIMEOUT 60)
mps_add_test(unit_scene_overrides unit test/unit/scene_overrides_test.cpp TIMEOUT 60)
mps_add_test(unit_particles_permute unit test/unit/particles_permute_test.cpp TIMEOUT 60)
mps_add_test(unit_tool_set unit test/unit/tool_set_test.cpp TIMEOUT 60)
mps_add_test(unit_time_step unit test/unit/time_step_test.cpp TIMEOUT 60)
mps_add_test(unit_constitutive_model unit test/unit/constitutive_model_test.cpp TIMEOUT 60)
mps_add_test(unit_log_conformation unit test/unit/log_conformation_test.cpp TIMEOUT 60)
mps_add_test(unit_oldroyd_b_channel_series unit test/unit/oldroyd_b_channel_series_test.cpp TIMEOUT 60)
mps_add_test(unit_thread_break unit test/unit/thread_break_test.cpp TIMEOUT 60)
mps_add_test(unit_surface_tension unit test/unit/surface_tension_test.cpp TIMEOUT 60)
mps_add_test(unit_viscoelastic_surface_traction unit test/unit/viscoelastic_surface_traction_test.cpp TIMEOUT 60)
mps_add_test(unit_viscoelastic_artificial_stress unit test/unit/viscoelastic_artificial_stress_test.cpp TIMEOUT 60)
mps_add_test(unit_viscoelastic_surface_pressure unit test/unit/viscoelastic_surface_pressure_test.cpp TIMEOUT 60)
mps_add_test(unit_viscoelastic_velocity_gradient unit test/unit/viscoelastic_velocity_gradient_test.cpp TIMEOUT 60)
mps_add_test(unit_particle_shifting unit test/unit/particle_shifting_test.cpp TIMEOUT 60)
mps_add_test(unit_contact unit test/unit/contact_test.cpp TIMEOUT 60)
mps_add_test(unit_rupture unit test/unit/rupture_test.cpp TIMEOUT 60)
mps_add_test(unit_elastic_stress unit test/unit/elastic_stress_test.cpp TIMEOUT 60)
mps_add_test(unit_implicit_solid unit test/unit/implicit_solid_test.cpp TIMEOUT 60)
mps_add_test(unit_bleeding unit test/unit/bleeding_test.cpp TIMEOUT 60)
mps_add_test(unit_patient_geometry unit test/unit/patient_geometry_test.cpp TIMEOUT 60)
if(TARGET unit_patient_geometry)  # the test writes its NIfTI volumes with nifticlib
  target_include_directories(unit_patient_geometry PRIVATE ${NIFTI_INCLUDE_DIR})
  target_link_libraries(unit_patient_geometry ${NIFTI2_LIBRARY} ${ZNZ_LIBRARY})
endif()
mps_add_test(unit_particle_surface unit test/unit/particle_surface_test.cpp TIMEOUT 60)
mps_add_test(unit_step_allocations unit test/unit/step_allocations_test.cpp TIMEOUT 300)
mps_add_test(unit_wall_push_out unit test/unit/wall_push_out_test.cpp TIMEOUT 60)
mps_add_test(unit_no_penetration unit test/unit/no_penetration_test.cpp TIMEOUT 60)

# ---- validation: physics against independent answers -------------------------------------------
mps_add_test(validation_tool_buoyancy validation test/validation/tool_buoyancy_test.cpp TIMEOUT 300)
mps_add_test(validation_cantilever validation test/validation/cantilever_test.cpp TIMEOUT 300)
mps_add_test(validation_filled_ring validation test/validation/filled_ring_test.cpp TIMEOUT 300)
mps_add_test(validation_viscoelastic_shear_wave validation test/validation/viscoelastic_shear_wave_test.cpp TIMEOUT 300)
mps_add_test(validation_viscoelastic_channel validation test/validation/viscoelastic_channel_test.cpp TIMEOUT 600)
# Label validation_long: outside scripts/run_tests.sh (ctest -LE validation_long); run with
# ctest -L validation_long.
mps_add_test(validation_long_viscoelastic_channel validation_long
  test/validation/viscoelastic_channel_convergence_test.cpp TIMEOUT 1800)
mps_add_test(validation_laplace_pressure validation test/validation/laplace_pressure_test.cpp TIMEOUT 300)
mps_add_test(validation_inflow_outflow validation test/validation/inflow_outflow_test.cpp TIMEOUT 300)
mps_add_test(validation_vessel_bleeding validation test/validation/vessel_bleeding_test.cpp TIMEOUT 120)
mps_add_test(validation_vessel_lumen validation test/validation/vessel_lumen_test.cpp TIMEOUT 120)
mps_add_test(validation_spinnability_order validation test/validation/spinnability_order_test.cpp
  TIMEOUT 900)
# A few hundred particles: one thread is faster than two (fork/join per elastic sub-step dominates).
foreach(t validation_cantilever validation_filled_ring validation_vessel_bleeding validation_vessel_lumen
    unit_contact unit_rupture unit_bleeding unit_implicit_solid validation_viscoelastic_channel
    validation_long_viscoelastic_channel)
  if(TARGET ${t})
    set_tests_properties(_ctest_${PROJECT_NAME}_gtest_${t} PROPERTIES ENVIRONMENT "OMP_NUM_THREADS=1")
  endif()
endforeach()

# ---- limits (label "limits"): physics the engine does not meet today, run on demand
# (scripts/run_tests.sh leaves the labels "limits" and "long" out unless given arguments;
# `ctest -L limits`). Each test says what it measures and what it should be.
if(TARGET validation_vessel_lumen)
  add_test(NAME limits_vessel_tube_squeeze COMMAND validation_vessel_lumen
    --gtest_filter=VesselLumen3D.DISABLED_SqueezedTubeKeepsItsBlood --gtest_also_run_disabled_tests)
  set_tests_properties(limits_vessel_tube_squeeze PROPERTIES LABELS "limits" TIMEOUT 300
    ENVIRONMENT "OMP_NUM_THREADS=1")
endif()

# ---- long (label "long"): validation runs of many minutes, out of the default run (`ctest -L long`)
if(TARGET validation_spinnability_order)
  add_test(NAME spinnability_order_seeds COMMAND validation_spinnability_order)
  set_tests_properties(spinnability_order_seeds PROPERTIES LABELS "long" TIMEOUT 2400
    ENVIRONMENT "MPS_SPINNABILITY_SEEDS=3")
endif()

# ---- stability: the hard-case suite -------------------------------------------------------------
mps_add_test(stability_hard_cases stability test/stability/hard_cases_test.cpp TIMEOUT 600)
mps_add_test(stability_bubble stability test/stability/bubble_test.cpp TIMEOUT 300)
mps_add_test(stability_vessel_hard_cases stability test/stability/vessel_hard_cases_test.cpp TIMEOUT 600)
mps_add_test(stability_vessel_rupture stability test/stability/vessel_rupture_test.cpp TIMEOUT 120)
mps_add_test(stability_spinnability stability test/stability/spinnability_test.cpp TIMEOUT 400)
mps_add_test(stability_viscoelastic_channel stability test/stability/viscoelastic_channel_test.cpp
  TIMEOUT 300)
mps_add_test(stability_cut_at_peak_pressure stability test/stability/cut_at_peak_pressure_test.cpp
  TIMEOUT 120)
mps_add_test(stability_pulsatile_long_run stability test/stability/pulsatile_long_run_test.cpp
  TIMEOUT 900)
mps_add_test(stability_aorta stability test/stability/aorta_test.cpp TIMEOUT 600)
mps_add_test(stability_dam_break_3d_corner stability test/stability/dam_break_3d_corner_test.cpp
  TIMEOUT 900)
foreach(t stability_vessel_hard_cases stability_vessel_rupture stability_cut_at_peak_pressure
    stability_pulsatile_long_run stability_viscoelastic_channel)
  if(TARGET ${t})
    set_tests_properties(_ctest_${PROJECT_NAME}_gtest_${t} PROPERTIES ENVIRONMENT "OMP_NUM_THREADS=1")
  endif()
endforeach()

# ---- ROS layer ---------------------------------------------------------------------------------
# conversions (no roscore): label unit, links the ROS wrapper library too.
mps_add_test(unit_ros_conversions unit test/unit/ros_conversions_test.cpp TIMEOUT 60)
if(TARGET unit_ros_conversions)
  target_link_libraries(unit_ros_conversions mps_ros)
endif()

# rostests (label "ros"): each .test file starts mps_sim_node on rostest's own roscore (a random
# port) and runs a gtest client or hztest against it. CTest names: _ctest_mps_sim_rostest_test_ros_<file>.
find_package(rostest REQUIRED)
# mps_add_rostest(NAME TEST_FILE SOURCE... [TIMEOUT seconds])
function(mps_add_rostest name launch)
  cmake_parse_arguments(ARG "" "TIMEOUT" "" ${ARGN})
  if(NOT ARG_TIMEOUT)
    set(ARG_TIMEOUT 300)
  endif()
  add_rostest_gtest(${name} ${launch} ${ARG_UNPARSED_ARGUMENTS})
  if(NOT TARGET ${name})
    return()
  endif()
  # The sources have their own main (ros::init before the tests): no gtest_main.
  target_link_libraries(${name} mps_ros ${catkin_LIBRARIES})
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR}/test/ros)
  target_compile_definitions(${name} PRIVATE MPS_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    MPS_SIM_NODE="$<TARGET_FILE:mps_sim_node>")
  target_compile_options(${name} PRIVATE -Wall -Wextra)
  add_dependencies(${name} mps_sim_node)
  string(REPLACE "/" "_" test_name "${launch}")
  set_tests_properties(_ctest_${PROJECT_NAME}_rostest_${test_name}
    PROPERTIES LABELS "ros" TIMEOUT ${ARG_TIMEOUT})
endfunction()

mps_add_rostest(ros_realtime_test test/ros/realtime.test test/ros/realtime_test.cpp TIMEOUT 120)
mps_add_rostest(ros_lockstep_test test/ros/lockstep.test test/ros/lockstep_test.cpp TIMEOUT 300)
mps_add_rostest(ros_bad_input_test test/ros/bad_input.test test/ros/bad_input_test.cpp TIMEOUT 180)
mps_add_rostest(ros_cut_test test/ros/cut.test test/ros/cut_test.cpp TIMEOUT 180)
mps_add_rostest(ros_interactive_test test/ros/interactive.test test/ros/interactive_test.cpp TIMEOUT 180)
mps_add_rostest(ros_sim_time_test test/ros/sim_time.test test/ros/sim_time_test.cpp TIMEOUT 180)
mps_add_rostest(ros_tf_source_test test/ros/tf_source.test test/ros/tf_source_test.cpp TIMEOUT 180)
mps_add_rostest(ros_multi_tool_test test/ros/multi_tool.test test/ros/multi_tool_test.cpp
  TIMEOUT 180)
mps_add_rostest(ros_nodelet_test test/ros/nodelet.test test/ros/nodelet_test.cpp TIMEOUT 180)
if(TARGET ros_nodelet_test)
  add_dependencies(ros_nodelet_test mps_sim_nodelet)
endif()

# Every launch file parses and names existing packages and executables (roslaunch-check, no
# roscore; scene.launch's required `scene` arg may stay unset).
find_package(roslaunch REQUIRED)
roslaunch_add_file_check(launch IGNORE_UNSET_ARGS USE_TEST_DEPENDENCIES DEPENDENCIES mps_sim_node)
set_tests_properties(_ctest_${PROJECT_NAME}_roslaunch-check_launch PROPERTIES LABELS "ros" TIMEOUT 60)

# ---- physics validation against independent answers, and hard cases (label validation/stability)
# Hydrostatics (rho g h), plane Poiseuille start-up and steady flow (Fourier series / parabola),
# dam-break front against Martin & Moyce (1952); large time steps and forced rollbacks
# (the long run, Courant sweep and overlapping start are in hard_cases_test.cpp). The measured errors and the reasons for each tolerance are in
# the comments at the top of each file.
mps_add_test(validation_hydrostatic_tank validation test/validation/hydrostatic_test.cpp TIMEOUT 180)
mps_add_test(validation_poiseuille_series validation test/validation/poiseuille_test.cpp TIMEOUT 180)
mps_add_test(validation_dam_break_front validation test/validation/dam_break_test.cpp TIMEOUT 180)
mps_add_test(stability_dam_break_large_dt stability test/stability/dam_break_courant_test.cpp TIMEOUT 300)
mps_add_test(stability_rollback stability test/stability/rollback_test.cpp TIMEOUT 180)
# These small 2D runs gain nothing from threads, and on a shared, oversubscribed machine libgomp's
# default busy-waiting made a 7 s run take 57 s (measured, 2 cores, load ~4): let idle threads sleep.
foreach(t validation_hydrostatic_tank validation_poiseuille_series validation_dam_break_front
    stability_dam_break_large_dt stability_rollback stability_hard_cases
    validation_tool_buoyancy)
  if(TARGET ${t})
    set_tests_properties(_ctest_${PROJECT_NAME}_gtest_${t} PROPERTIES ENVIRONMENT "OMP_WAIT_POLICY=PASSIVE")
  endif()
endforeach()

# ---- accuracy (label accuracy): the quick accuracy-versus-cost report runs end to end, and every
# row's error is within the bound of its reference (scripts/check_accuracy.py states each budget);
# the 3D vessel's rows (the CI-sized vessel against the chapter-size run) match the published
# report, docs/accuracy.csv
add_test(NAME accuracy_quick
  COMMAND mps_accuracy --quick --threads 1 --out ${CMAKE_BINARY_DIR}/accuracy
          --scenes-dir ${PROJECT_SOURCE_DIR}/config/scenes)
set_tests_properties(accuracy_quick PROPERTIES LABELS "accuracy" TIMEOUT 1200
  ENVIRONMENT "OMP_WAIT_POLICY=PASSIVE" FIXTURES_SETUP accuracy_report)
add_test(NAME accuracy_quick_bounds
  COMMAND ${PYTHON_EXECUTABLE} ${PROJECT_SOURCE_DIR}/scripts/check_accuracy.py
          ${CMAKE_BINARY_DIR}/accuracy/accuracy.csv --report ${PROJECT_SOURCE_DIR}/docs/accuracy.csv)
set_tests_properties(accuracy_quick_bounds PROPERTIES LABELS "accuracy" TIMEOUT 60
  FIXTURES_REQUIRED accuracy_report)

# ---- fuzz corpora (label unit): every committed fuzz input through the fuzzer's own entry point,
# built as a plain executable (fuzz/corpus_replay_main.cpp: no libFuzzer, no sanitizer). Seeds and
# corpus both; a failure prints the input last.
# Each links the layer its fuzzer links (CMakeLists.txt's fuzzing block).
foreach(target scene_loader geometry_loader)
  add_executable(${target}_corpus_replay fuzz/${target}_fuzzer.cpp fuzz/corpus_replay_main.cpp)
endforeach()
target_link_libraries(scene_loader_corpus_replay mps_app)
target_link_libraries(geometry_loader_corpus_replay mps_scene)
foreach(target scene_loader geometry_loader)
  add_test(NAME fuzz_corpus_${target}
    COMMAND ${target}_corpus_replay ${PROJECT_SOURCE_DIR}/test/fuzz/${target}
            ${PROJECT_SOURCE_DIR}/test/fuzz/${target}_corpus)
  set_tests_properties(fuzz_corpus_${target} PROPERTIES LABELS "unit" TIMEOUT 300
    ENVIRONMENT "OMP_NUM_THREADS=1")
endforeach()

# ---- docs: every table of results in README.md and docs/*.md is what scripts/docs_tables.py makes
# from its result file in docs/ (label unit: no simulation, a fraction of a second) -------------
add_test(NAME docs_tables_fresh
  COMMAND ${PYTHON_EXECUTABLE} ${PROJECT_SOURCE_DIR}/scripts/docs_tables.py --check)
set_tests_properties(docs_tables_fresh PROPERTIES LABELS "unit" TIMEOUT 60)

# The per-scene RViz views are written from the scene files by scripts/make_rviz_configs.py: a
# view that no longer matches its scene (a tool renamed, a body moved) fails here.
add_test(NAME rviz_configs_fresh
  COMMAND ${PYTHON_EXECUTABLE} ${PROJECT_SOURCE_DIR}/scripts/make_rviz_configs.py --check)
set_tests_properties(rviz_configs_fresh PROPERTIES LABELS "unit" TIMEOUT 60)
