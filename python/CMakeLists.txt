# The Python package `hbvp`: the pybind11 module hbvp._hbvp over the public C++ API, and a thin
# pure-Python layer (hbvp/__init__.py) that checks and converts numpy input. Built for Debian's
# /usr/bin/python3 (another python3 may come first on PATH).
if(NOT DEFINED Python_EXECUTABLE AND EXISTS /usr/bin/python3)
  set(Python_EXECUTABLE /usr/bin/python3)
endif()
set(PYBIND11_FINDPYTHON ON)
find_package(pybind11 2.6 CONFIG REQUIRED)

pybind11_add_module(_hbvp MODULE NO_EXTRAS
    src/module.cpp
    src/bind_explore.cpp
    src/bind_maps.cpp
    src/bind_paths.cpp
    src/bind_replan.cpp
    src/bind_solve.cpp)
target_include_directories(_hbvp PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(_hbvp PRIVATE hbvp::build_settings hbvp::core hbvp::io hbvp::json)

# The package in the build tree, <build>/python/hbvp: the module beside the Python files, so
# that PYTHONPATH=<build>/python imports it (the tests do).
set(HBVP_PYTHON_FILES hbvp/__init__.py)
set_target_properties(_hbvp PROPERTIES LIBRARY_OUTPUT_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}/hbvp)
foreach(f IN LISTS HBVP_PYTHON_FILES)
  configure_file(${f} ${CMAKE_CURRENT_BINARY_DIR}/${f} COPYONLY)
endforeach()

# For Debian's python3: `cmake --install <build> --component python` (scripts/demo.sh) puts the
# package in its site folder, /usr/local/lib/python3.X/dist-packages. Not part of a plain
# install, whose prefix is the C++ package's.
execute_process(COMMAND ${Python_EXECUTABLE} -c "import sysconfig; print(sysconfig.get_path('platlib'))"
                OUTPUT_VARIABLE HBVP_PYTHON_PLATLIB OUTPUT_STRIP_TRAILING_WHITESPACE)
set(HBVP_PYTHON_INSTALL_DIR "${HBVP_PYTHON_PLATLIB}" CACHE PATH
    "Where `cmake --install --component python` puts the hbvp Python package")
install(TARGETS _hbvp LIBRARY DESTINATION ${HBVP_PYTHON_INSTALL_DIR}/hbvp
        COMPONENT python EXCLUDE_FROM_ALL)
install(FILES ${HBVP_PYTHON_FILES} DESTINATION ${HBVP_PYTHON_INSTALL_DIR}/hbvp
        COMPONENT python EXCLUDE_FROM_ALL)

if(HBVP_BUILD_TESTS)
  # One ctest test per pytest file, so that ctest runs them in parallel.
  set(HBVP_PYTHON_TESTS test_arrays test_costs test_solve test_paths test_replan test_shared_maps)
  foreach(t IN LISTS HBVP_PYTHON_TESTS)
    add_test(NAME python.${t}
             COMMAND ${Python_EXECUTABLE} -m pytest -q -p no:cacheprovider
                     ${CMAKE_CURRENT_SOURCE_DIR}/tests/${t}.py)
    set_tests_properties(python.${t} PROPERTIES
        ENVIRONMENT "PYTHONDONTWRITEBYTECODE=1;PYTHONPATH=${CMAKE_CURRENT_BINARY_DIR};HBVP_SHARED_DIR=${HBVP_SHARED_DIR};HBVP_CLI=$<TARGET_FILE:hbvp>;HBVP_DATA_DIR=${PROJECT_SOURCE_DIR}/data"
        LABELS "python;unit")
  endforeach()
  set_tests_properties(python.test_shared_maps PROPERTIES LABELS "python;maps")
endif()
