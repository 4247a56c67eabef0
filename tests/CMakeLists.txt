find_package(GTest REQUIRED)
include(GoogleTest)
find_package(Eigen3 3.3 REQUIRED NO_MODULE)  # test oracle only (SparseLU)

find_package(nlohmann_json 3 REQUIRED)

# One executable per component test file, so each can be built and run on its own.
set(HBVP_TESTS
    test_anytime
    test_cli
    test_costs
    test_costs_maps
    test_default_solver
    test_environment
    test_explore
    test_field_hashes
    test_free_box
    test_galerkin
    test_goal_relaxation
    test_io_changes
    test_io_fuzz
    test_io_image
    test_io_malformed
    test_io_movingai
    test_io_ros
    test_io_writers
    test_level_kernels
    test_log_layers
    test_log_tree
    test_logspace
    test_logspace_maps
    test_map_families
    test_path
    test_path_maps
    test_problem
    test_replan
    test_search
    test_search_scen
    test_simd_widths
    test_solve_linear
    test_solve_shared_maps
    test_solver_reuse
    test_threads
    test_validity
    test_validity_maps
    test_worklist_relaxation)
set(HBVP_MAP_TESTS
    test_costs_maps
    test_field_hashes
    test_logspace_maps
    test_path_maps
    test_search_scen
    test_solve_shared_maps
    test_threads
    test_validity_maps)
# The direct-solve oracle, compiled once (Eigen's SparseLU is slow to compile).
add_library(hbvp_test_oracle STATIC solve_oracle.cpp)
target_link_libraries(hbvp_test_oracle PUBLIC hbvp::core PRIVATE hbvp::build_settings Eigen3::Eigen)
foreach(name ${HBVP_TESTS})
  add_executable(${name} ${name}.cpp)
  # src/ too: a few tests check internal components (test_galerkin).
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR} ${PROJECT_SOURCE_DIR}/src)
  target_link_libraries(${name} PRIVATE hbvp::build_settings hbvp::core hbvp::io
                                        hbvp_test_oracle GTest::gtest_main)
  # GoogleTest's header, parsed once for every test file (2 s a file).
  if(name STREQUAL test_anytime)
    target_precompile_headers(${name} PRIVATE <gtest/gtest.h>)
  else()
    target_precompile_headers(${name} REUSE_FROM test_anytime)
  endif()
  target_compile_definitions(${name} PRIVATE HBVP_SHARED_DIR="${HBVP_SHARED_DIR}"
                                             HBVP_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
                                             HBVP_CLI_PATH="$<TARGET_FILE:hbvp>")
  if(HBVP_SANITIZE)
    target_compile_definitions(${name} PRIVATE HBVP_SANITIZED_BUILD=1)
  endif()
  add_dependencies(${name} hbvp)
  # One CTest test per GoogleTest case, listed when ctest runs: `ctest -j` then spreads the
  # long suites (every shared map in the log-space and path tests) over the cores.
  # Labels: `maps` for the suites that solve every shared map (seconds to minutes; under the
  # sanitizers they keep the small maps), `unit` for the rest (`ctest -L unit`: a minute).
  if(name IN_LIST HBVP_MAP_TESTS)
    set(label maps)
  else()
    set(label unit)
  endif()
  gtest_discover_tests(${name} DISCOVERY_MODE PRE_TEST PROPERTIES TIMEOUT 900 LABELS ${label})
endforeach()
# test_level_kernels calls the vector helpers of every width (src/kernels/simd.hpp) directly; as
# in hbvp_core, GCC's note on the ABI of passing wide vectors does not apply to inlined code.
target_compile_options(test_level_kernels PRIVATE -Wno-psabi)
target_link_libraries(test_cli PRIVATE nlohmann_json::nlohmann_json)
# The layout: no folder of src/ includes one above it.
add_test(NAME Layout.NoFolderIncludesOneAboveIt
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/check_layers.sh)
set_tests_properties(Layout.NoFolderIncludesOneAboveIt PROPERTIES LABELS unit)
