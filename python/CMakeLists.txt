# The Python package wheelset_kin (pybind11): python/wheelset_kin/ (the pure-Python part, the
# stubs) and the extension wheelset_kin._core compiled from two translation units
# (bindings_geometry.cpp: profiles, track, contact, EN 15302; bindings_motion.cpp: Taylor, orbits,
# analyse()). The library's headers are heavy to parse, so the bindings are kept to these two.
#
# Found: Debian's interpreter (/usr/bin/python3, whose python3-numpy and python3-pybind11 are
# installed) unless Python3_EXECUTABLE is given. Built into <build>/python, so that
# PYTHONPATH=<build>/python imports it; installed into WHEELSET_PYTHON_INSTALL_DIR under the prefix.

if(NOT DEFINED Python3_EXECUTABLE AND EXISTS /usr/bin/python3)
  set(Python3_EXECUTABLE /usr/bin/python3 CACHE FILEPATH "The Python interpreter of the module")
endif()
find_package(Python3 3.8 COMPONENTS Interpreter Development.Module QUIET)
set(wheelset_python_missing "")
if(NOT Python3_FOUND)
  set(wheelset_python_missing "Python 3 (interpreter and development files: python3-dev)")
else()
  execute_process(COMMAND ${Python3_EXECUTABLE} -c "import numpy" RESULT_VARIABLE numpy_result
                  OUTPUT_QUIET ERROR_QUIET)
  if(NOT numpy_result EQUAL 0)
    set(wheelset_python_missing "numpy for ${Python3_EXECUTABLE} (python3-numpy)")
  else()
    find_package(pybind11 2.10 CONFIG QUIET)
    if(NOT pybind11_FOUND)
      set(wheelset_python_missing "pybind11 (pybind11-dev, python3-pybind11)")
    endif()
  endif()
endif()

# On by default when everything is found; off under the sanitizers (an extension module cannot
# be loaded into an interpreter that was not built with ASan).
set(wheelset_python_default ON)
if(wheelset_python_missing OR WHEELSET_SANITIZE)
  set(wheelset_python_default OFF)
endif()
option(WHEELSET_BUILD_PYTHON "Build the Python package wheelset_kin (pybind11)"
       ${wheelset_python_default})
if(NOT WHEELSET_BUILD_PYTHON)
  if(wheelset_python_missing)
    message(STATUS "Python package wheelset_kin not built: ${wheelset_python_missing} not found")
  elseif(WHEELSET_SANITIZE)
    message(STATUS "Python package wheelset_kin not built: off under WHEELSET_SANITIZE")
  else()
    message(STATUS "Python package wheelset_kin not built (WHEELSET_BUILD_PYTHON=OFF)")
  endif()
  return()
endif()
if(wheelset_python_missing)
  message(FATAL_ERROR "WHEELSET_BUILD_PYTHON=ON needs ${wheelset_python_missing}")
endif()
message(STATUS "Python package wheelset_kin: ${Python3_EXECUTABLE} (${Python3_VERSION}), "
               "pybind11 ${pybind11_VERSION}")

set(WHEELSET_PYTHON_INSTALL_DIR
    "lib/python${Python3_VERSION_MAJOR}.${Python3_VERSION_MINOR}/site-packages"
    CACHE STRING "Where the package wheelset_kin is installed (relative: under the prefix)")

find_package(nlohmann_json 3 REQUIRED)  # analyse(): the CLI's JSON document (src/report.hpp)
set(package_dir ${CMAKE_BINARY_DIR}/python/wheelset_kin)
# NO_EXTRAS: no link-time optimisation (it would compile the library's templates again at link).
pybind11_add_module(wheelset_kin_core MODULE NO_EXTRAS bindings_geometry.cpp bindings_motion.cpp)
set_target_properties(wheelset_kin_core PROPERTIES OUTPUT_NAME _core
                      LIBRARY_OUTPUT_DIRECTORY ${package_dir})
target_link_libraries(wheelset_kin_core PRIVATE wheelset_cli nlohmann_json::nlohmann_json
                                                wheelset_build_flags)
target_compile_definitions(wheelset_kin_core PRIVATE WHEELSET_VERSION="${PROJECT_VERSION}")

# The pure-Python files next to the extension, in the build tree.
set(package_files __init__.py __init__.pyi _core.pyi py.typed)
set(copied "")
foreach(file ${package_files})
  add_custom_command(OUTPUT ${package_dir}/${file}
    COMMAND ${CMAKE_COMMAND} -E copy_if_different
            ${CMAKE_CURRENT_SOURCE_DIR}/wheelset_kin/${file} ${package_dir}/${file}
    DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/wheelset_kin/${file})
  list(APPEND copied ${package_dir}/${file})
endforeach()
add_custom_target(wheelset_kin_python ALL DEPENDS ${copied})
add_dependencies(wheelset_kin_core wheelset_kin_python)

install(TARGETS wheelset_kin_core LIBRARY DESTINATION ${WHEELSET_PYTHON_INSTALL_DIR}/wheelset_kin)
foreach(file ${package_files})
  install(FILES wheelset_kin/${file} DESTINATION ${WHEELSET_PYTHON_INSTALL_DIR}/wheelset_kin)
endforeach()

# pytest (tests/python) and the example, label "python"; not under the sanitizers (an
# instrumented extension does not load into the system's interpreter).
if(WHEELSET_BUILD_TESTS AND NOT WHEELSET_SANITIZE)
  set(python_env
    "PYTHONPATH=${CMAKE_BINARY_DIR}/python"
    "PYTHONDONTWRITEBYTECODE=1"
    "MPLBACKEND=Agg"
    "WHEELSET_KIN_CLI=$<TARGET_FILE:wheelset-kin>"
    "WHEELSET_PROFILE_DIR=${WHEELSET_PROFILE_DIR}"
    "WHEELSET_SHARED_DIR=${WHEELSET_SHARED_DIR}")
  add_test(NAME python.pytest
    COMMAND ${Python3_EXECUTABLE} -m pytest -q -p no:cacheprovider ${PROJECT_SOURCE_DIR}/tests/python
    WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
  add_test(NAME python.example_s1002_uic60
    COMMAND ${Python3_EXECUTABLE} ${PROJECT_SOURCE_DIR}/examples/s1002_uic60.py
            --out ${CMAKE_CURRENT_BINARY_DIR}/example_s1002_uic60
            --profiles ${WHEELSET_PROFILE_DIR})
  add_test(NAME python.installed
    COMMAND ${CMAKE_COMMAND} -DBUILD_DIR=${CMAKE_BINARY_DIR}
            -DPREFIX=${CMAKE_CURRENT_BINARY_DIR}/installed -DSITE=${WHEELSET_PYTHON_INSTALL_DIR}
            -DPYTHON=${Python3_EXECUTABLE} -P ${CMAKE_CURRENT_SOURCE_DIR}/check_install.cmake)
  set_tests_properties(python.installed PROPERTIES LABELS python TIMEOUT 300)
  set_tests_properties(python.pytest python.example_s1002_uic60 PROPERTIES
    LABELS python ENVIRONMENT "${python_env}" TIMEOUT 300)
endif()
