# hbvp::core: the planner itself. The standard library and OpenMP (libgomp) only.
file(GLOB HBVP_CORE_SOURCES CONFIGURE_DEPENDS
     ${CMAKE_CURRENT_SOURCE_DIR}/grid/*.cpp
     ${CMAKE_CURRENT_SOURCE_DIR}/solve/*.cpp
     ${CMAKE_CURRENT_SOURCE_DIR}/multigrid/*.cpp
     ${CMAKE_CURRENT_SOURCE_DIR}/logspace/*.cpp
     ${CMAKE_CURRENT_SOURCE_DIR}/path/*.cpp
     ${CMAKE_CURRENT_SOURCE_DIR}/search/*.cpp
     ${CMAKE_CURRENT_SOURCE_DIR}/plan/*.cpp)
add_library(hbvp_core ${HBVP_CORE_SOURCES})
add_library(hbvp::core ALIAS hbvp_core)
target_include_directories(hbvp_core PUBLIC ${PROJECT_SOURCE_DIR}/include
                                     PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
# OpenMP (GCC's libgomp) runs the row bands of the kernels on the solve's threads
# (src/solve/parallel.hpp).
find_package(OpenMP REQUIRED COMPONENTS CXX)
target_link_libraries(hbvp_core PUBLIC hbvp::build_settings PRIVATE OpenMP::OpenMP_CXX)
# The vector kernels are compiled for AVX-512 and AVX2 too (src/solve/simd.hpp); without
# contraction into FMA every width rounds as the baseline's does, so a solve gives the same
# field and the same cycle count on every x86-64 machine (test_simd_widths).
# -Wno-psabi: the vector helpers are always inlined, so the ABI for passing 32- and 64-byte
# vectors that GCC notes for baseline code never applies (a pragma does not silence the note).
target_compile_options(hbvp_core PRIVATE -ffp-contract=off -Wno-psabi)
set_target_properties(hbvp_core PROPERTIES POSITION_INDEPENDENT_CODE ON)

# hbvp::io: map readers and result writers, a thin layer over Debian's libraries.
find_package(yaml-cpp REQUIRED)
find_package(PNG REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
file(GLOB HBVP_IO_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/io/*.cpp)
add_library(hbvp_io ${HBVP_IO_SOURCES})
add_library(hbvp::io ALIAS hbvp_io)
target_include_directories(hbvp_io PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(hbvp_io PUBLIC hbvp::core nlohmann_json::nlohmann_json
                              PRIVATE yaml-cpp PNG::PNG)
