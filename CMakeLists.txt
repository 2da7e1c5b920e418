cmake_minimum_required(VERSION 3.16)
project(mps_sim CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()

set(ROS_COMPONENTS roscpp std_msgs geometry_msgs sensor_msgs visualization_msgs std_srvs tf2_ros
  diagnostic_updater nodelet)
find_package(catkin REQUIRED COMPONENTS ${ROS_COMPONENTS} message_generation)
find_package(Eigen3 REQUIRED NO_MODULE)
find_package(yaml-cpp REQUIRED)
find_package(OpenMP REQUIRED)
find_package(urdfdom REQUIRED)
find_path(CHOLMOD_INCLUDE_DIR cholmod.h PATH_SUFFIXES suitesparse REQUIRED)
find_library(CHOLMOD_LIBRARY cholmod REQUIRED)
# Algebraic multigrid for the PPE (preconditioner: amg): hypre, built on MPI in Debian.
find_package(MPI REQUIRED COMPONENTS CXX)
find_path(HYPRE_INCLUDE_DIR HYPRE.h PATH_SUFFIXES hypre REQUIRED)
find_library(HYPRE_LIBRARY HYPRE REQUIRED)
# Geometry: patient images (NIfTI), triangle meshes (assimp) and level sets / iso-surfaces (OpenVDB).
# Debian ships FindOpenVDB.cmake (no config file) under the multiarch library folder.
find_file(OPENVDB_FIND_MODULE FindOpenVDB.cmake
  PATH_SUFFIXES lib/${CMAKE_LIBRARY_ARCHITECTURE}/cmake/OpenVDB lib/cmake/OpenVDB
                lib64/cmake/OpenVDB share/OpenVDB/cmake)
if(OPENVDB_FIND_MODULE)
  get_filename_component(OPENVDB_MODULE_DIR ${OPENVDB_FIND_MODULE} DIRECTORY)
  list(APPEND CMAKE_MODULE_PATH ${OPENVDB_MODULE_DIR})
endif()
find_package(OpenVDB REQUIRED)
# Debian's NIFTIConfig.cmake names /usr/lib/libznz.so.3.0.0, which the package does not install.
find_path(NIFTI_INCLUDE_DIR nifti2_io.h PATH_SUFFIXES nifti REQUIRED)
find_library(NIFTI2_LIBRARY nifti2 REQUIRED)
find_library(ZNZ_LIBRARY znz REQUIRED)
find_package(assimp REQUIRED CONFIG)

add_message_files(FILES BleedingEvent.msg SimEvent.msg SimStatus.msg)
add_service_files(FILES Cut.srv)
generate_messages(DEPENDENCIES std_msgs geometry_msgs)

catkin_package(
  INCLUDE_DIRS include
  LIBRARIES mps_core mps_mps mps_pressure mps_effects mps_sim mps_io mps_scene mps_app mps_ros
  CATKIN_DEPENDS ${ROS_COMPONENTS} message_runtime
)

# ---- the ROS-free engine: one library per layer, each linking only the layers below ------------
# (docs/architecture.md). Linked with --no-undefined, so a call into a layer above fails to link;
# test/layers/check_layers.py (CTest unit_layers) checks the includes against the same order.
# mps_layer(NAME SOURCES... [PUBLIC libs...] [PRIVATE libs...])
function(mps_layer name)
  cmake_parse_arguments(ARG "" "" "PUBLIC;PRIVATE" ${ARGN})
  add_library(${name} ${ARG_UNPARSED_ARGUMENTS})
  target_include_directories(${name} PUBLIC include)
  target_link_libraries(${name} PUBLIC ${ARG_PUBLIC} PRIVATE ${ARG_PRIVATE})
  target_link_options(${name} PRIVATE -Wl,--no-undefined)
  target_compile_options(${name} PRIVATE -Wall -Wextra)
endfunction()

mps_layer(mps_core
  src/core/events.cpp
  src/core/particles.cpp
  src/core/tool_set.cpp
  src/core/world.cpp
  PUBLIC Eigen3::Eigen OpenMP::OpenMP_CXX)
mps_layer(mps_mps
  src/mps/neighbor_search.cpp
  src/mps/pair_distances.cpp
  src/mps/particle_shifting.cpp
  src/mps/reference_density.cpp
  src/mps/surface_mesh.cpp
  src/mps/wall_surface.cpp
  PUBLIC mps_core)
mps_layer(mps_pressure
  src/pressure/amg_cg_solver.cpp
  src/pressure/capillary_pressure.cpp
  src/pressure/cg_solver.cpp
  src/pressure/cholmod_solver.cpp
  src/pressure/ppe_system.cpp
  src/pressure/pressure_projection.cpp
  src/pressure/pressure_solver.cpp
  src/pressure/surface_detector.cpp
  PUBLIC mps_mps
  PRIVATE ${CHOLMOD_LIBRARY} ${HYPRE_LIBRARY} MPI::MPI_CXX)
target_include_directories(mps_pressure PRIVATE ${CHOLMOD_INCLUDE_DIR} ${HYPRE_INCLUDE_DIR})
mps_layer(mps_effects
  src/effects/bleeding.cpp
  src/effects/bubble_watch.cpp
  src/effects/contact.cpp
  src/effects/elasticity.cpp
  src/effects/elasticity/bond_preconditioner.cpp
  src/effects/elasticity/elastic_energy.cpp
  src/effects/elasticity/implicit_solid.cpp
  src/effects/gravity.cpp
  src/effects/inflow_outflow.cpp
  src/effects/no_penetration.cpp
  src/effects/surface_tension.cpp
  src/effects/thread_break.cpp
  src/effects/vessel_lining.cpp
  src/effects/viscoelastic/constitutive_model.cpp
  src/effects/viscoelastic/log_conformation.cpp
  src/effects/viscoelastic/viscoelastic_stress.cpp
  src/effects/viscosity.cpp
  PUBLIC mps_pressure
  PRIVATE ${CHOLMOD_LIBRARY})
# BondPreconditioner (the implicit solid's) holds its CHOLMOD factor by value.
target_include_directories(mps_effects PUBLIC ${CHOLMOD_INCLUDE_DIR})
mps_layer(mps_sim
  src/sim/particle_collision.cpp
  src/sim/probes.cpp
  src/sim/stepper.cpp
  src/sim/time_step.cpp
  src/sim/tool_wrench.cpp
  PUBLIC mps_effects)
mps_layer(mps_io
  src/io/csv_writer.cpp
  src/io/particle_surface.cpp
  src/io/vtu_writer.cpp
  PUBLIC mps_mps
  PRIVATE OpenVDB::openvdb)
mps_layer(mps_scene
  src/scene/body_reader.cpp
  src/scene/domain_reader.cpp
  src/scene/effect_readers.cpp
  src/scene/effect_registry.cpp
  src/scene/geometry_cache.cpp
  src/scene/image_geometry.cpp
  src/scene/key_table.cpp
  src/scene/level_set_shape.cpp
  src/scene/material_keys.cpp
  src/scene/material_reader.cpp
  src/scene/mesh_geometry.cpp
  src/scene/output_reader.cpp
  src/scene/overrides.cpp
  src/scene/param_reader.cpp
  src/scene/pipeline_reader.cpp
  src/scene/probe_registry.cpp
  src/scene/scene_keys.cpp
  src/scene/scene_loader.cpp
  src/scene/scene_particles.cpp
  src/scene/scene_reference.cpp
  src/scene/settings_readers.cpp
  src/scene/shape_reader.cpp
  src/scene/shapes.cpp
  src/scene/tool_reader.cpp
  src/scene/urdf_tool.cpp
  PUBLIC mps_sim mps_io yaml-cpp
  PRIVATE OpenVDB::openvdb assimp::assimp ${urdfdom_LIBRARIES} ${NIFTI2_LIBRARY} ${ZNZ_LIBRARY})
target_include_directories(mps_scene PRIVATE ${urdfdom_INCLUDE_DIRS} ${NIFTI_INCLUDE_DIR})
mps_layer(mps_app
  src/app/session.cpp
  src/app/simulation_run.cpp
  PUBLIC mps_scene)

# ---- the ROS layer: a thin wrapper around the engine -------------------------------------------
add_library(mps_ros src/ros/conversions.cpp src/ros/sim_node.cpp)
target_include_directories(mps_ros PUBLIC include ${catkin_INCLUDE_DIRS})
target_link_libraries(mps_ros PUBLIC mps_app ${catkin_LIBRARIES})
target_link_options(mps_ros PRIVATE -Wl,--no-undefined)
add_dependencies(mps_ros ${PROJECT_NAME}_generate_messages_cpp)
target_compile_options(mps_ros PRIVATE -Wall -Wextra)

add_executable(mps_sim_node src/nodes/mps_sim_node.cpp)
target_link_libraries(mps_sim_node mps_ros)
add_library(mps_sim_nodelet src/nodes/sim_nodelet.cpp)
target_link_libraries(mps_sim_nodelet mps_ros)

# ---- tools ------------------------------------------------------------------------------------------
add_executable(mps_run src/tools/mps_run.cpp)
target_link_libraries(mps_run mps_app)

add_executable(mps_bench src/tools/mps_bench.cpp)
target_link_libraries(mps_bench mps_app)

add_executable(mps_accuracy src/tools/mps_accuracy.cpp)
target_link_libraries(mps_accuracy mps_app)

# ---- fuzzing (scripts/fuzz.sh): clang with -fsanitize=fuzzer-no-link,address,undefined ----------
option(MPS_BUILD_FUZZERS "Build the libFuzzer targets (needs clang)" OFF)
if(MPS_BUILD_FUZZERS)
  add_executable(scene_loader_fuzzer fuzz/scene_loader_fuzzer.cpp)
  target_link_libraries(scene_loader_fuzzer mps_app)
  target_link_options(scene_loader_fuzzer PRIVATE -fsanitize=fuzzer)
  add_executable(geometry_loader_fuzzer fuzz/geometry_loader_fuzzer.cpp)
  target_link_libraries(geometry_loader_fuzzer mps_scene)
  target_link_options(geometry_loader_fuzzer PRIVATE -fsanitize=fuzzer)
endif()

install(TARGETS mps_core mps_mps mps_pressure mps_effects mps_sim mps_io mps_scene mps_app mps_ros
  mps_sim_node mps_sim_nodelet mps_run mps_bench mps_accuracy
  ARCHIVE DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  LIBRARY DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  RUNTIME DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})
install(DIRECTORY include/mps_sim/ DESTINATION ${CATKIN_PACKAGE_INCLUDE_DESTINATION})
install(DIRECTORY config launch DESTINATION ${CATKIN_PACKAGE_SHARE_DESTINATION})
install(FILES nodelet_plugins.xml DESTINATION ${CATKIN_PACKAGE_SHARE_DESTINATION})
# The shipped tool trajectories (bags) that the launch files play: $(find mps_sim)/data/trajectories.
install(DIRECTORY data DESTINATION ${CATKIN_PACKAGE_SHARE_DESTINATION})
# The plot and conversion tools for a run's outputs (rosrun mps_sim plot_probes.py RUN_DIR) and the
# reader module they share; the figure and data generators (scripts/figures, scripts/data) are
# development tools, run from the source tree.
catkin_install_python(PROGRAMS
  scripts/bag_to_csv.py
  scripts/plot_bleeding.py
  scripts/plot_bubble.py
  scripts/plot_node_run.py
  scripts/plot_probes.py
  scripts/plot_spinnability.py
  scripts/plot_vessel_run.py
  DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})
install(FILES scripts/mps_output.py DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})

# ---- tests ------------------------------------------------------------------------------------------
if(CATKIN_ENABLE_TESTING)
  include(test/tests.cmake)
endif()
