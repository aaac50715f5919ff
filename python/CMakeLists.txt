# The Python module `wmr` (pybind11 from Debian): build/python/wmr*.so, imported with
# PYTHONPATH=build/python. The static libraries it links must be position independent.
# Debian's python3 (which has python3-numpy and python3-pytest), not another one first on PATH
if(NOT DEFINED Python3_EXECUTABLE AND EXISTS /usr/bin/python3)
  set(Python3_EXECUTABLE /usr/bin/python3)
endif()
find_package(Python3 REQUIRED COMPONENTS Interpreter Development)
find_package(pybind11 CONFIG QUIET)
if(NOT pybind11_FOUND)
  message(FATAL_ERROR "pybind11 not found: tools/setup.sh installs pybind11-dev (or configure with -DWMR_PYTHON=OFF)")
endif()

set_target_properties(wmr_core wmr_mujoco wmr_app PROPERTIES POSITION_INDEPENDENT_CODE ON)

pybind11_add_module(wmr_python MODULE NO_EXTRAS
  bind_batch.cc
  bind_compare.cc
  bind_sweep.cc
  bind_model.cc
  bind_run.cc
  bind_scenario.cc
  bind_simulation.cc
  cells.cc
  py_controller.cc
  wmr_module.cc
)
set_target_properties(wmr_python PROPERTIES OUTPUT_NAME wmr LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/python)
# The module's parts written in Python are real files (linted, measured by the function-length test),
# run into its namespace at import: embedded at build time, so that the extension needs nothing
# beside it (build/python holds only what Python imports).
set(wmr_embedded ${CMAKE_BINARY_DIR}/embedded_python)
foreach(part IN ITEMS "wmr_side;kPythonSide" "wmr_env;kPythonEnv")
  list(GET part 0 file)
  list(GET part 1 name)
  add_custom_command(OUTPUT ${wmr_embedded}/${file}.py.h
    COMMAND ${CMAKE_COMMAND} -DIN=${CMAKE_CURRENT_SOURCE_DIR}/${file}.py -DOUT=${wmr_embedded}/${file}.py.h -DNAME=${name}
            -P ${CMAKE_CURRENT_SOURCE_DIR}/embed_python.cmake
    DEPENDS ${file}.py embed_python.cmake
    COMMENT "Embedding python/${file}.py in the module" VERBATIM)
  target_sources(wmr_python PRIVATE ${wmr_embedded}/${file}.py.h)
endforeach()
target_include_directories(wmr_python PRIVATE ${wmr_embedded})
target_link_libraries(wmr_python PRIVATE wmr_app)
# which Python the module is built for, so that another one importing it hears which and how
execute_process(COMMAND ${Python3_EXECUTABLE} -c "import sys; print(sys.base_prefix, end='')"
                OUTPUT_VARIABLE wmr_python_base)
target_compile_definitions(wmr_python PRIVATE
  WMR_VERSION="${PROJECT_VERSION}"
  WMR_PYTHON_EXECUTABLE="${Python3_EXECUTABLE}"
  WMR_PYTHON_VERSION="${Python3_VERSION}"
  WMR_PYTHON_BASE="${wmr_python_base}"
  WMR_PYTHON_MODULE_DIR="${CMAKE_BINARY_DIR}/python")
# A Python of another version finds no compiled module of its own in build/python and imports this
# file instead, which says which Python the module is for and how to use it.
configure_file(${CMAKE_CURRENT_SOURCE_DIR}/wmr_other_python.py.in ${CMAKE_BINARY_DIR}/python/wmr.py @ONLY)
# `wmr bench` times a Python controller through it (tools/bench_python.py)
target_compile_definitions(wmr_app PRIVATE WMR_PYTHON_DIR="${CMAKE_BINARY_DIR}/python")

add_test(NAME python_module COMMAND ${Python3_EXECUTABLE} -m pytest -q -p no:cacheprovider ${PROJECT_SOURCE_DIR}/tests/python)
set_tests_properties(python_module PROPERTIES
  ENVIRONMENT "PYTHONPATH=${CMAKE_BINARY_DIR}/python;WMR_CLI=$<TARGET_FILE:wmr>;WMR_SOURCE_DIR=${PROJECT_SOURCE_DIR}")
