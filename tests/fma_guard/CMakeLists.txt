# The FMA guard alone (tests/fma_guard_test.sh configures this with and
# without -mfma): cmake/HydroarcNoFma.cmake as the top-level project includes it.
cmake_minimum_required(VERSION 3.25)
project(hydroarc_fma_guard LANGUAGES CXX)
include(${HYDROARC_SOURCE_DIR}/cmake/HydroarcNoFma.cmake)
