# hbvp serve: the planner behind an HTTP API and a browser viewer (issue: live view). A thin
# layer on the public API: the service (planner_service.cpp, JSON in and out, testable without
# a network), the HTTP layer (http_server.cpp, Debian's cpp-httplib), and the page
# (server/web/), embedded in the binary.
find_package(PkgConfig REQUIRED)
# Debian's cpp-httplib is a compiled library built with OpenSSL, zlib and Brotli support: its
# pkg-config flags keep the header's declarations the same as the library's.
pkg_check_modules(HTTPLIB REQUIRED IMPORTED_TARGET GLOBAL cpp-httplib)

set(HBVP_WEB_FILES ${CMAKE_CURRENT_SOURCE_DIR}/web/index.html
                   ${CMAKE_CURRENT_SOURCE_DIR}/web/viewer.js
                   ${CMAKE_CURRENT_SOURCE_DIR}/web/viewer.css)
add_custom_command(
    OUTPUT ${CMAKE_CURRENT_BINARY_DIR}/web_assets.cpp
    COMMAND ${CMAKE_COMMAND} -DOUT=${CMAKE_CURRENT_BINARY_DIR}/web_assets.cpp
            "-DFILES=${HBVP_WEB_FILES}" -P ${CMAKE_CURRENT_SOURCE_DIR}/embed_web.cmake
    DEPENDS ${HBVP_WEB_FILES} ${CMAKE_CURRENT_SOURCE_DIR}/embed_web.cmake
    COMMENT "Embedding the viewer's page"
    VERBATIM)

add_library(hbvp_server STATIC
    src/http_server.cpp
    src/planner_service.cpp
    ${CMAKE_CURRENT_BINARY_DIR}/web_assets.cpp)
add_library(hbvp::server ALIAS hbvp_server)
target_include_directories(hbvp_server PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(hbvp_server PUBLIC hbvp::core hbvp::json
                                  PRIVATE hbvp::build_settings PkgConfig::HTTPLIB)

if(HBVP_BUILD_TESTS)
  find_package(GTest REQUIRED)
  include(GoogleTest)
  foreach(name test_service test_http)
    add_executable(${name} tests/${name}.cpp)
    target_link_libraries(${name} PRIVATE hbvp::build_settings hbvp::server hbvp::io
                                          PkgConfig::HTTPLIB GTest::gtest_main)
    target_compile_definitions(${name} PRIVATE HBVP_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
    gtest_discover_tests(${name} DISCOVERY_MODE PRE_TEST PROPERTIES TIMEOUT 300 LABELS unit)
  endforeach()
  # The viewer in Debian's chromium, driven by Playwright (npm, server/tests/browser; its
  # node_modules come from scripts/install-deps.sh). A screenshot goes to the build folder.
  find_program(HBVP_NPX npx)
  find_program(HBVP_CHROMIUM NAMES chromium chromium-browser)
  if(HBVP_NPX AND HBVP_CHROMIUM AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/tests/browser/node_modules)
    add_test(NAME Viewer.Browser
             COMMAND ${HBVP_NPX} playwright test
             WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}/tests/browser)
    set_tests_properties(Viewer.Browser PROPERTIES
        ENVIRONMENT "HBVP_CLI=$<TARGET_FILE:hbvp>;HBVP_DATA_DIR=${PROJECT_SOURCE_DIR}/data;HBVP_OUT_DIR=${PROJECT_BINARY_DIR};HBVP_CHROMIUM=${HBVP_CHROMIUM}"
        LABELS "unit;browser" TIMEOUT 300)
  else()
    message(WARNING "hbvp: the viewer's browser tests need npx, chromium and "
                    "server/tests/browser/node_modules (bash scripts/install-deps.sh)")
  endif()
endif()
