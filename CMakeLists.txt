cmake_minimum_required(VERSION 3.25)
project(hbvp VERSION 0.2.0 LANGUAGES CXX)
include(GNUInstallDirs)

option(HBVP_BUILD_TESTS "Build the GoogleTest suite" ON)
option(HBVP_BUILD_BENCH "Build the Google Benchmark binaries" ON)
option(HBVP_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
# The Python bindings load into an unsanitised interpreter, so a sanitised build leaves them out.
if(HBVP_SANITIZE)
  set(HBVP_PYTHON_DEFAULT OFF)
else()
  set(HBVP_PYTHON_DEFAULT ON)
endif()
option(HBVP_BUILD_PYTHON "Build the Python package (pybind11, for /usr/bin/python3)"
       ${HBVP_PYTHON_DEFAULT})
set(HBVP_SHARED_DIR "${PROJECT_SOURCE_DIR}/../shared" CACHE PATH
    "Folder holding the third-party maps (shared/maps) used by tests and benchmarks")

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

# Project-wide settings live on interface targets, never in global flags.
add_library(hbvp_build_settings INTERFACE)
add_library(hbvp::build_settings ALIAS hbvp_build_settings)
target_compile_features(hbvp_build_settings INTERFACE cxx_std_20)
target_compile_options(hbvp_build_settings INTERFACE -Wall -Wextra -Wpedantic)
if(HBVP_SANITIZE)
  target_compile_options(hbvp_build_settings INTERFACE -fsanitize=address,undefined
                                                       -fno-omit-frame-pointer -fno-sanitize-recover=all)
  target_link_options(hbvp_build_settings INTERFACE -fsanitize=address,undefined)
  # -O1 -g1, after the build type's -O2 -g: the sanitized build compiles in half the time, its
  # tests run as fast, and the reports keep their line numbers.
  target_compile_options(hbvp_build_settings INTERFACE -O1 -g1)
  # Uninitialised level arrays start as NaN (src/kernels/level_memory.hpp): a read before write
  # shows up in the tests.
  target_compile_definitions(hbvp_build_settings INTERFACE HBVP_POISON_UNINITIALISED)
endif()

# hbvp/version.hpp: the project's version, for the code that includes it.
configure_file(include/hbvp/version.hpp.in ${PROJECT_BINARY_DIR}/include/hbvp/version.hpp @ONLY)

# Before any folder adds a test (server/ and python/ have their own).
if(HBVP_BUILD_TESTS)
  enable_testing()
endif()
add_subdirectory(src)
add_subdirectory(server)
add_subdirectory(apps)

# The package: headers, libraries, the CLI, and hbvpConfig.cmake with the exported targets
# hbvp::core, hbvp::io and hbvp::hbvp, so that find_package(hbvp 0.2) works from another
# project (examples/cpp; scripts/test.sh installs to a temporary prefix and builds it).
include(CMakePackageConfigHelpers)
install(TARGETS hbvp_core hbvp_io hbvp_all EXPORT hbvpTargets
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
        LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(TARGETS hbvp RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(DIRECTORY include/hbvp DESTINATION ${CMAKE_INSTALL_INCLUDEDIR} PATTERN "*.in" EXCLUDE)
install(FILES ${PROJECT_BINARY_DIR}/include/hbvp/version.hpp
        DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/hbvp)
set(HBVP_CMAKE_DIR ${CMAKE_INSTALL_LIBDIR}/cmake/hbvp)
install(EXPORT hbvpTargets NAMESPACE hbvp:: DESTINATION ${HBVP_CMAKE_DIR})
configure_package_config_file(cmake/hbvpConfig.cmake.in ${PROJECT_BINARY_DIR}/hbvpConfig.cmake
                              INSTALL_DESTINATION ${HBVP_CMAKE_DIR})
write_basic_package_version_file(${PROJECT_BINARY_DIR}/hbvpConfigVersion.cmake
                                 COMPATIBILITY SameMinorVersion)
install(FILES ${PROJECT_BINARY_DIR}/hbvpConfig.cmake ${PROJECT_BINARY_DIR}/hbvpConfigVersion.cmake
        DESTINATION ${HBVP_CMAKE_DIR})

if(HBVP_BUILD_TESTS)
  add_subdirectory(tests)
endif()
if(HBVP_BUILD_BENCH)
  add_subdirectory(bench)
endif()
if(HBVP_BUILD_PYTHON)
  add_subdirectory(python)
endif()
