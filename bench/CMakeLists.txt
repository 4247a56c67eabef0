find_package(benchmark REQUIRED)
find_package(CLI11 REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
set(HBVP_BENCHES
    bench_costs
    bench_families
    bench_logspace
    bench_paper
    bench_replan
    bench_search
    bench_simd
    bench_solve
    bench_threads)
foreach(name ${HBVP_BENCHES})
  add_executable(${name} ${name}.cpp)
  target_link_libraries(${name} PRIVATE hbvp::build_settings hbvp::core hbvp::io
                                        benchmark::benchmark)
  target_compile_definitions(${name} PRIVATE HBVP_SHARED_DIR="${HBVP_SHARED_DIR}")
endforeach()
# Their own mains, with options (bench_paper writes JSON too).
target_link_libraries(bench_paper PRIVATE CLI11::CLI11 nlohmann_json::nlohmann_json)
# bench_simd switches the vector kernels' width, an internal setting (src/kernels/simd.hpp).
target_include_directories(bench_simd PRIVATE ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(bench_costs PRIVATE CLI11::CLI11)
target_link_libraries(bench_families PRIVATE CLI11::CLI11)
target_link_libraries(bench_threads PRIVATE CLI11::CLI11)
# hbvp serve under load (its own main): an in-process server and 32 loopback clients.
add_executable(bench_serve bench_serve.cpp)
target_link_libraries(bench_serve PRIVATE hbvp::build_settings hbvp::server hbvp::io
                                          PkgConfig::HTTPLIB)
target_compile_definitions(bench_serve PRIVATE HBVP_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
