find_package(GTest REQUIRED)
include(GoogleTest)
find_package(Eigen3 3.3 REQUIRED NO_MODULE)  # test oracle only (SparseLU)

# One executable per component test file, so each can be built and run on its own.
file(GLOB HBVP_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test_*.cpp)
foreach(src ${HBVP_TEST_SOURCES})
  get_filename_component(name ${src} NAME_WE)
  add_executable(${name} ${src})
  # src/ too: a few tests check internal components (test_galerkin).
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR} ${PROJECT_SOURCE_DIR}/src)
  target_link_libraries(${name} PRIVATE hbvp::core hbvp::io GTest::gtest_main Eigen3::Eigen)
  target_compile_definitions(${name} PRIVATE HBVP_SHARED_DIR="${HBVP_SHARED_DIR}"
                                             HBVP_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
                                             HBVP_CLI_PATH="$<TARGET_FILE:hbvp>")
  if(HBVP_SANITIZE)
    target_compile_definitions(${name} PRIVATE HBVP_SANITIZED_BUILD=1)
  endif()
  add_dependencies(${name} hbvp)
  # One CTest test per GoogleTest case, listed when ctest runs: `ctest -j` then spreads the
  # long suites (every shared map in the log-space and path tests) over the cores.
  gtest_discover_tests(${name} DISCOVERY_MODE PRE_TEST PROPERTIES TIMEOUT 900)
endforeach()
# test_level_kernels calls the vector helpers of every width (src/solve/simd.hpp) directly; as
# in hbvp_core, GCC's note on the ABI of passing wide vectors does not apply to inlined code.
target_compile_options(test_level_kernels PRIVATE -Wno-psabi)
