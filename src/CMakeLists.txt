# hbvp::core: the planner itself. The standard library and OpenMP (libgomp) only.
# Sources are listed, not globbed. The folders in the order of their dependencies, each
# including only those before it (grid and util: the vocabulary everything uses):
#   kernels/    vector and thread primitives, level memory
#   qspace/     the q-space levels, their sweeps and passes, the stationary solvers
#   multigrid/  Algorithms 1-2, Galerkin coarse levels, the q-space FMG
#   logspace/   the log-space solvers (LogGs, the log-space multigrid)
#   exact/      direct eliminations on trees of cells and of corridors
#   solver/     solve() and Solver, the default's strategy, the free cells' box, the workspace
#   path/, search/, plan/   streamlines and validity, graph search, anytime and replanning
add_library(hbvp_core
    grid/costs.cpp
    grid/map_families.cpp
    grid/map_random.cpp
    grid/occupancy_map.cpp
    grid/problem.cpp
    grid/random_environment.cpp
    grid/reachability.cpp
    kernels/level_memory.cpp
    kernels/parallel.cpp
    kernels/simd_lanes.cpp
    qspace/level_kernels.cpp
    qspace/q_level.cpp
    qspace/red_black_sweep.cpp
    qspace/stationary.cpp
    qspace/worklist_relaxation.cpp
    multigrid/banded_lu.cpp
    multigrid/fmg_linear.cpp
    multigrid/galerkin_cycle.cpp
    multigrid/galerkin_fit.cpp
    multigrid/galerkin_reuse.cpp
    multigrid/galerkin_rows.cpp
    multigrid/galerkin_setup.cpp
    multigrid/galerkin_smooth.cpp
    multigrid/goal_relaxation.cpp
    multigrid/hierarchy.cpp
    logspace/log_bands.cpp
    logspace/log_common.cpp
    logspace/log_gauss_seidel.cpp
    logspace/log_march.cpp
    logspace/log_multigrid.cpp
    logspace/log_residual.cpp
    logspace/w_amg.cpp
    logspace/w_krylov.cpp
    logspace/w_system.cpp
    exact/log_layers.cpp
    exact/log_tree.cpp
    solver/free_box.cpp
    solver/solver.cpp
    solver/strategy.cpp
    path/clearance.cpp
    path/inflation.cpp
    path/metrics.cpp
    path/streamline.cpp
    path/validity.cpp
    search/astar.cpp
    search/dijkstra_field.cpp
    search/line_of_sight.cpp
    search/supercover.cpp
    plan/anytime.cpp
    plan/explore.cpp
    plan/replanner.cpp)
add_library(hbvp::core ALIAS hbvp_core)
set_target_properties(hbvp_core PROPERTIES EXPORT_NAME core OUTPUT_NAME hbvp_core
                                           POSITION_INDEPENDENT_CODE ON)
target_compile_features(hbvp_core PUBLIC cxx_std_20)
target_include_directories(hbvp_core
                           PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include>
                                  $<BUILD_INTERFACE:${PROJECT_BINARY_DIR}/include>
                                  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>
                           PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
# OpenMP (GCC's libgomp) runs the row bands of the kernels on the solve's threads
# (src/kernels/parallel.hpp). Warnings and sanitizers stay with this build (BUILD_INTERFACE):
# an installed hbvp imposes neither on its users.
find_package(OpenMP REQUIRED COMPONENTS CXX)
target_link_libraries(hbvp_core PRIVATE $<BUILD_INTERFACE:hbvp::build_settings>
                                        OpenMP::OpenMP_CXX)
# The vector kernels are compiled for AVX-512 and AVX2 too (src/kernels/simd.hpp); without
# contraction into FMA every width rounds as the baseline's does, so a solve gives the same
# field and the same cycle count on every x86-64 machine (test_simd_widths).
# -Wno-psabi: the vector helpers are always inlined, so the ABI for passing 32- and 64-byte
# vectors that GCC notes for baseline code never applies (a pragma does not silence the note).
target_compile_options(hbvp_core PRIVATE -ffp-contract=off -Wno-psabi)

# hbvp::io: map readers and result writers, a thin layer over Debian's libraries.
find_package(yaml-cpp REQUIRED)
find_package(PNG REQUIRED)
add_library(hbvp_io
    io/atomic_file.cpp
    io/change_file.cpp
    io/field_png.cpp
    io/image_map.cpp
    io/movingai_reader.cpp
    io/npy_io.cpp
    io/paths_csv.cpp
    io/pgm_decoder.cpp
    io/png_decoder.cpp
    io/png_encoder.cpp
    io/ros_reader.cpp)
add_library(hbvp::io ALIAS hbvp_io)
set_target_properties(hbvp_io PROPERTIES EXPORT_NAME io OUTPUT_NAME hbvp_io
                                         POSITION_INDEPENDENT_CODE ON)
target_include_directories(hbvp_io PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(hbvp_io PUBLIC hbvp::core
                              PRIVATE $<BUILD_INTERFACE:hbvp::build_settings> yaml-cpp PNG::PNG)

# hbvp::json: the reports as JSON, shared by the CLI and the Python bindings so that both give
# the same objects. Internal to the build (not installed); nlohmann-json is linked only here.
find_package(nlohmann_json 3 REQUIRED)
add_library(hbvp_json STATIC json/report_json.cpp)
add_library(hbvp::json ALIAS hbvp_json)
set_target_properties(hbvp_json PROPERTIES POSITION_INDEPENDENT_CODE ON)
target_include_directories(hbvp_json PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(hbvp_json PUBLIC hbvp::core nlohmann_json::nlohmann_json
                                PRIVATE hbvp::build_settings)

# hbvp::hbvp: both, what an application links.
add_library(hbvp_all INTERFACE)
add_library(hbvp::hbvp ALIAS hbvp_all)
set_target_properties(hbvp_all PROPERTIES EXPORT_NAME hbvp)
target_link_libraries(hbvp_all INTERFACE hbvp::core hbvp::io)
