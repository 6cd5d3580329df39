# A project outside hydroarc's tree that uses the installed package: built by
# tests/install_test.sh with CMAKE_PREFIX_PATH = the install prefix.
cmake_minimum_required(VERSION 3.25)
project(hydroarc_consumer LANGUAGES C CXX)

set(HYDROARC_SOURCE_DIR "" CACHE PATH "hydroarc's source tree (for examples/c_loop.c)")

find_package(hydroarc REQUIRED)
message(STATUS "hydroarc ${hydroarc_VERSION} from ${hydroarc_DIR}")

# C++: the embeddable core only. No C++ standard is set here: hydroarc::core
# carries its own (cxx_std_20).
add_executable(core_consumer core_consumer.cpp)
target_link_libraries(core_consumer PRIVATE hydroarc::core)
target_compile_options(core_consumer PRIVATE -Wall -Wextra -Werror)

# C: the example loop against the installed shared C library.
add_executable(c_loop_consumer ${HYDROARC_SOURCE_DIR}/examples/c_loop.c)
set_target_properties(c_loop_consumer PROPERTIES C_STANDARD 11 C_STANDARD_REQUIRED ON)
target_link_libraries(c_loop_consumer PRIVATE hydroarc::c m)
target_compile_options(c_loop_consumer PRIVATE -Wall -Wextra -Werror)
