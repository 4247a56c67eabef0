# A program that uses an installed hbvp, as a user's project does:
#   cmake --install build/release --prefix /opt/hbvp
#   cmake -S examples/cpp -B build/example -DCMAKE_PREFIX_PATH=/opt/hbvp
#   cmake --build build/example && build/example/plan_map data/maps/arena2.map 1 112 268 190
cmake_minimum_required(VERSION 3.25)
project(hbvp_example LANGUAGES CXX)

find_package(hbvp 0.2 REQUIRED)

add_executable(plan_map plan_map.cpp)
target_link_libraries(plan_map PRIVATE hbvp::hbvp)
