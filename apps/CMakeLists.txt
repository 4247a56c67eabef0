find_package(CLI11 REQUIRED)
# The command-line tool: one file per subcommand.
add_executable(hbvp
    hbvp/main.cpp
    hbvp/cli_common.cpp
    hbvp/cmd_check.cpp
    hbvp/cmd_explore.cpp
    hbvp/cmd_info.cpp
    hbvp/cmd_plan.cpp
    hbvp/cmd_replan.cpp
    hbvp/cmd_scen.cpp
    hbvp/cmd_serve.cpp)
target_link_libraries(hbvp PRIVATE hbvp::build_settings hbvp::core hbvp::io hbvp::json hbvp::server
                                   CLI11::CLI11)
