find_package(benchmark REQUIRED)
find_package(CLI11 REQUIRED)
file(GLOB HBVP_BENCH_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/bench_*.cpp)
foreach(src ${HBVP_BENCH_SOURCES})
  get_filename_component(name ${src} NAME_WE)
  add_executable(${name} ${src})
  target_link_libraries(${name} PRIVATE hbvp::core hbvp::io benchmark::benchmark)
  target_compile_definitions(${name} PRIVATE HBVP_SHARED_DIR="${HBVP_SHARED_DIR}")
endforeach()
target_link_libraries(bench_paper PRIVATE CLI11::CLI11)  # its own main, with options
# bench_simd switches the vector kernels' width, an internal setting (src/solve/simd.hpp).
target_include_directories(bench_simd PRIVATE ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(bench_families PRIVATE CLI11::CLI11)  # its own main, with options
target_link_libraries(bench_threads PRIVATE CLI11::CLI11)  # its own main, with options
