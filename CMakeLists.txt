cmake_minimum_required(VERSION 3.25)
project(hydroarc VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()

include(cmake/HydroarcNoFma.cmake)  # the reference bits need a target without FMA

option(HYDROARC_BUILD_TESTS "Build the test suite" ON)
option(HYDROARC_WARNINGS_AS_ERRORS "Treat warnings as errors" ON)

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(tomlplusplus REQUIRED)
find_package(CLI11 REQUIRED)
find_package(Threads REQUIRED)
option(HYDROARC_BUILD_PYTHON "Build the Python bindings (pybind11)" ON)
# Debian's interpreter by default: the one python3-matplotlib, numpy and
# pybind11 are built for (not whichever python3 is first on PATH).
if(NOT DEFINED Python3_EXECUTABLE AND EXISTS /usr/bin/python3)
  set(Python3_EXECUTABLE /usr/bin/python3 CACHE FILEPATH "Python interpreter")
endif()
if(HYDROARC_BUILD_PYTHON)
  find_package(Python3 COMPONENTS Interpreter Development.Module REQUIRED)
else()
  find_package(Python3 COMPONENTS Interpreter)
endif()
if(NOT Python3_EXECUTABLE)
  set(Python3_EXECUTABLE /usr/bin/python3)
endif()

set(HYDROARC_WARNINGS -Wall -Wextra -Wpedantic -Wshadow -Wconversion)
if(HYDROARC_WARNINGS_AS_ERRORS)
  list(APPEND HYDROARC_WARNINGS -Werror)
endif()

# The layers, one folder and one target each; a target sees only the headers
# of the targets it links, so a forbidden include does not compile:
#   hydroarc::interface  the plant/controller boundary types (header only)
#   hydroarc::core       nn, estimation, control: what an embedded target links
#                        (no toml++, no threads, no file I/O)
#   hydroarc::model      the plant physics, sensors and signals (never control/)
#   hydroarc::sim        scenario, closed loop, plant simulator, controller factory
#   hydroarc::config     the scenario schema as TOML files and --set (toml++)
#   hydroarc::outputs    run directories, time-series writers, progress (threads, HDF5)
#   hydroarc::eval       thread pool, tuner, profiles, comparison
#   hydroarc::campaign   campaign specs, draws, engine, aggregates, robust tuning
#   hydroarc::app        the three above
#   hydroarc::c          the C library: core + sim + config, nothing of app
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
include(cmake/HydroarcLayer.cmake)
add_subdirectory(src/interface)
# The installed headers need C++20: say so to every consumer of the layers.
target_compile_features(hydroarc_interface INTERFACE cxx_std_20)
include(cmake/HydroarcVersion.cmake)
add_subdirectory(src/core)
add_subdirectory(src/model)
add_subdirectory(src/sim)
add_subdirectory(src/config)
# MPI (OpenMPI from Debian): the campaign engine across ranks, in the CLI only
# (hydroarc_campaign_mpi, src/app/campaign; HYDROARC_WITH_MPI is defined for the
# CLI, never for a library layer).
option(HYDROARC_MPI "Build hydroarc campaign with MPI when MPI is found" ON)
if(HYDROARC_MPI)
  find_package(MPI COMPONENTS CXX)
endif()
if(HYDROARC_MPI AND MPI_CXX_FOUND)
  set(HYDROARC_WITH_MPI ON)
  message(STATUS "hydroarc campaign: MPI ${MPI_CXX_VERSION} (mpiexec: ${MPIEXEC_EXECUTABLE})")
else()
  set(HYDROARC_WITH_MPI OFF)
  message(STATUS "hydroarc campaign: threads only (no MPI found)")
endif()
add_subdirectory(src/app)
add_subdirectory(src/capi)
add_subdirectory(src/matlab)  # hydroarc_mex.mex when Octave is found (HYDROARC_BUILD_OCTAVE)

add_executable(c_loop examples/c_loop.c)
set_target_properties(c_loop PROPERTIES C_STANDARD 11 C_STANDARD_REQUIRED ON)
target_link_libraries(c_loop PRIVATE hydroarc::c m)
target_compile_options(c_loop PRIVATE ${HYDROARC_WARNINGS})

# Where cmake --install puts the Python package, relative to the prefix: Debian's
# dist-packages, on the path of Debian's python3 for the prefixes /usr and /usr/local.
set(HYDROARC_INSTALL_PYTHONDIR lib/python3/dist-packages)
add_executable(hydroarc_cli apps/cli/main.cpp apps/cli/common.cpp apps/cli/run.cpp
  apps/cli/tune.cpp apps/cli/compare.cpp apps/cli/campaign.cpp apps/cli/python_commands.cpp apps/cli/keys.cpp)
set_target_properties(hydroarc_cli PROPERTIES OUTPUT_NAME hydroarc)
target_link_libraries(hydroarc_cli PRIVATE hydroarc::app CLI11::CLI11)
target_compile_options(hydroarc_cli PRIVATE ${HYDROARC_WARNINGS})
if(TARGET hydroarc_campaign_mpi)
  target_link_libraries(hydroarc_cli PRIVATE hydroarc_campaign_mpi)
  target_compile_definitions(hydroarc_cli PRIVATE HYDROARC_WITH_MPI)
endif()
# `hydroarc plot DIR` runs this interpreter on the source tree's python/ package.
target_compile_definitions(hydroarc_cli PRIVATE
  HYDROARC_PYTHON_EXECUTABLE="${Python3_EXECUTABLE}"
  HYDROARC_PYTHON_DIR="${PROJECT_SOURCE_DIR}/python"
  HYDROARC_PYTHON_INSTALL_DIR="${HYDROARC_INSTALL_PYTHONDIR}")

# Python package: build/python/hydroarc = the pure-Python modules + the _core extension.
if(HYDROARC_BUILD_PYTHON)
  set(PYBIND11_FINDPYTHON ON)
  find_package(pybind11 CONFIG REQUIRED)
  pybind11_add_module(hydroarc_python NO_EXTRAS src/python/bindings.cpp src/python/scenario.cpp
    src/python/loop.cpp src/python/campaign.cpp)
  target_link_libraries(hydroarc_python PRIVATE hydroarc::app)
  target_compile_options(hydroarc_python PRIVATE -Wall -Wextra)
  set(HYDROARC_PYDIR ${CMAKE_BINARY_DIR}/python/hydroarc)
  # INSTALL_RPATH_USE_LINK_PATH: the installed module keeps the HDF5 directory it
  # links from (Debian puts libhdf5_serial outside the loader's default path).
  set_target_properties(hydroarc_python PROPERTIES OUTPUT_NAME _core INSTALL_RPATH_USE_LINK_PATH ON
    LIBRARY_OUTPUT_DIRECTORY ${HYDROARC_PYDIR})
  file(GLOB HYDROARC_PY_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/python/hydroarc/*.py)
  add_custom_target(hydroarc_python_files ALL
    COMMAND ${CMAKE_COMMAND} -E make_directory ${HYDROARC_PYDIR}
    COMMAND ${CMAKE_COMMAND} -E copy_if_different ${HYDROARC_PY_SOURCES} ${HYDROARC_PYDIR}
    DEPENDS ${HYDROARC_PY_SOURCES}
    COMMENT "Copying the Python package into ${HYDROARC_PYDIR}")
endif()

include(cmake/HydroarcInstall.cmake)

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
  target_link_libraries(hydroarc_bench PRIVATE hydroarc::sim benchmark::benchmark)
  target_compile_options(hydroarc_bench PRIVATE ${HYDROARC_WARNINGS})
endif()
