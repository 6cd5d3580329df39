cmake_minimum_required(VERSION 3.25)
project(hydroarc VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()

option(HYDROARC_BUILD_TESTS "Build the test suite" ON)
option(HYDROARC_WARNINGS_AS_ERRORS "Treat warnings as errors" ON)

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(tomlplusplus REQUIRED)
find_package(CLI11 REQUIRED)

set(HYDROARC_WARNINGS -Wall -Wextra -Wpedantic -Wshadow -Wconversion)
if(HYDROARC_WARNINGS_AS_ERRORS)
  list(APPEND HYDROARC_WARNINGS -Werror)
endif()

# The library: model, networks, estimation, control, simulation, io.
add_library(hydroarc
  src/model/swing_cylinder.cpp
  src/model/signals.cpp
  src/model/sensors.cpp
  src/nn/rbf_network.cpp
  src/estimation/high_gain_observer.cpp
  src/control/nnarc.cpp
  src/control/nominal_model.cpp
  src/control/pid.cpp
  src/control/arc.cpp
  src/control/nnarc_state.cpp
  src/eval/controller_factory.cpp
  src/eval/parallel.cpp
  src/eval/tuning.cpp
  src/eval/comparison.cpp
  src/control/measurement_guard.cpp
  src/sim/closed_loop.cpp
  src/sim/plant_simulator.cpp
  src/sim/metrics.cpp
  src/io/config.cpp
  src/io/output.cpp
  src/io/progress.cpp
)
add_library(hydroarc::hydroarc ALIAS hydroarc)
target_include_directories(hydroarc PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>)
target_link_libraries(hydroarc PUBLIC Eigen3::Eigen PRIVATE tomlplusplus::tomlplusplus)
target_compile_options(hydroarc PRIVATE ${HYDROARC_WARNINGS})
set_target_properties(hydroarc PROPERTIES POSITION_INDEPENDENT_CODE ON)

# C API: one shared library, loadable from C drivers and from Python's ctypes.
add_library(hydroarc_c SHARED src/capi/hydroarc_c.cpp)
target_link_libraries(hydroarc_c PRIVATE hydroarc)
target_include_directories(hydroarc_c PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>)
target_compile_options(hydroarc_c PRIVATE ${HYDROARC_WARNINGS})

add_executable(c_loop examples/c_loop.c)
set_target_properties(c_loop PROPERTIES C_STANDARD 11 C_STANDARD_REQUIRED ON)
target_link_libraries(c_loop PRIVATE hydroarc_c m)
target_compile_options(c_loop PRIVATE ${HYDROARC_WARNINGS})

add_executable(hydroarc_cli apps/hydroarc_main.cpp)
set_target_properties(hydroarc_cli PROPERTIES OUTPUT_NAME hydroarc)
target_link_libraries(hydroarc_cli PRIVATE hydroarc CLI11::CLI11)
target_compile_options(hydroarc_cli PRIVATE ${HYDROARC_WARNINGS})
# `hydroarc plot DIR` runs this interpreter on the source tree's python/ package.
if(Python3_EXECUTABLE)
  set(HYDROARC_PLOT_PYTHON "${Python3_EXECUTABLE}")
else()
  set(HYDROARC_PLOT_PYTHON "/usr/bin/python3")
endif()
target_compile_definitions(hydroarc_cli PRIVATE
  HYDROARC_PYTHON_EXECUTABLE="${HYDROARC_PLOT_PYTHON}"
  HYDROARC_PYTHON_DIR="${PROJECT_SOURCE_DIR}/python")

# Python package: build/python/hydroarc = the pure-Python modules + the _core extension.
option(HYDROARC_BUILD_PYTHON "Build the Python bindings (pybind11)" ON)
if(HYDROARC_BUILD_PYTHON)
  set(PYBIND11_FINDPYTHON ON)
  find_package(Python3 COMPONENTS Interpreter Development.Module REQUIRED)
  find_package(pybind11 CONFIG REQUIRED)
  pybind11_add_module(hydroarc_python NO_EXTRAS src/python/bindings.cpp)
  target_link_libraries(hydroarc_python PRIVATE hydroarc)
  target_compile_options(hydroarc_python PRIVATE -Wall -Wextra)
  set(HYDROARC_PYDIR ${CMAKE_BINARY_DIR}/python/hydroarc)
  set_target_properties(hydroarc_python PROPERTIES OUTPUT_NAME _core
    LIBRARY_OUTPUT_DIRECTORY ${HYDROARC_PYDIR})
  file(GLOB HYDROARC_PY_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/python/hydroarc/*.py)
  add_custom_target(hydroarc_python_files ALL
    COMMAND ${CMAKE_COMMAND} -E make_directory ${HYDROARC_PYDIR}
    COMMAND ${CMAKE_COMMAND} -E copy_if_different ${HYDROARC_PY_SOURCES} ${HYDROARC_PYDIR}
    DEPENDS ${HYDROARC_PY_SOURCES}
    COMMENT "Copying the Python package into ${HYDROARC_PYDIR}")
endif()

if(HYDROARC_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()

# libFuzzer targets (clang only): make fuzz
option(HYDROARC_FUZZ "Build the libFuzzer targets" OFF)
if(HYDROARC_FUZZ)
  add_subdirectory(fuzz)
endif()

option(HYDROARC_BUILD_BENCH "Build the benchmarks (Google Benchmark)" ON)
if(HYDROARC_BUILD_BENCH)
  find_package(benchmark REQUIRED)
  add_executable(hydroarc_bench bench/bench_controller.cpp)
  target_link_libraries(hydroarc_bench PRIVATE hydroarc benchmark::benchmark)
  target_compile_options(hydroarc_bench PRIVATE ${HYDROARC_WARNINGS})
endif()
