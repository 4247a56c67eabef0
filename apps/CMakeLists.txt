find_package(CLI11 REQUIRED)
file(GLOB HBVP_CLI_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/hbvp/*.cpp)
add_executable(hbvp ${HBVP_CLI_SOURCES})
target_link_libraries(hbvp PRIVATE hbvp::core hbvp::io CLI11::CLI11)
