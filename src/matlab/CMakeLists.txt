# The MEX gateway for Octave and MATLAB (hydroarc_mex.mex, docs/matlab.md):
# mex.h's C API only, so the same sources build with MATLAB's `mex`. Here it is
# built against Octave's mex.h as mkoctfile --mex would (-shared -Bsymbolic,
# Octave's symbols resolved by the interpreter that loads it), linking the
# static layers (position-independent, CMAKE_POSITION_INDEPENDENT_CODE) of
# config, sim, model and core: nothing of app (no threads, no HDF5).
# HYDROARC_BUILD_OCTAVE: AUTO (default: when mkoctfile is found), ON (required), OFF.
set(HYDROARC_BUILD_OCTAVE AUTO CACHE STRING "Build the Octave MEX gateway (AUTO, ON, OFF)")
set_property(CACHE HYDROARC_BUILD_OCTAVE PROPERTY STRINGS AUTO ON OFF)
if(HYDROARC_BUILD_OCTAVE STREQUAL "OFF")
  return()
endif()
include(GNUInstallDirs)
find_program(HYDROARC_MKOCTFILE mkoctfile)
find_program(HYDROARC_OCTAVE_CLI octave-cli)
if(HYDROARC_MKOCTFILE)
  execute_process(COMMAND ${HYDROARC_MKOCTFILE} -p INCFLAGS
    OUTPUT_VARIABLE octave_incflags OUTPUT_STRIP_TRAILING_WHITESPACE RESULT_VARIABLE rc)
endif()
if(NOT HYDROARC_MKOCTFILE OR NOT rc EQUAL 0)
  if(HYDROARC_BUILD_OCTAVE STREQUAL "ON")
    message(FATAL_ERROR "HYDROARC_BUILD_OCTAVE=ON but Octave's mkoctfile was not found "
                        "(Debian: apt-get install octave-dev)")
  endif()
  message(STATUS "hydroarc_mex: not built (no mkoctfile; Debian: octave-dev)")
  return()
endif()
separate_arguments(octave_incflags UNIX_COMMAND "${octave_incflags}")
set(octave_includes)
foreach(f ${octave_incflags})
  if(f MATCHES "^-I(.+)$")
    list(APPEND octave_includes ${CMAKE_MATCH_1})
  endif()
endforeach()
message(STATUS "hydroarc_mex: Octave's mex.h from ${octave_includes}")

add_library(hydroarc_mex MODULE hydroarc_mex.cpp mex_args.cpp mex_out.cpp mex_registry.cpp)
target_include_directories(hydroarc_mex SYSTEM PRIVATE ${octave_includes})
target_link_libraries(hydroarc_mex PRIVATE hydroarc::config)
target_compile_options(hydroarc_mex PRIVATE ${HYDROARC_WARNINGS})
# Only mexFunction is exported; the static layers' symbols stay inside, so two
# MEX files with different hydroarc versions do not bind to each other.
target_link_options(hydroarc_mex PRIVATE -Wl,-Bsymbolic -Wl,--exclude-libs,ALL)
set_target_properties(hydroarc_mex PROPERTIES PREFIX "" SUFFIX ".mex"
  CXX_VISIBILITY_PRESET hidden VISIBILITY_INLINES_HIDDEN ON
  LIBRARY_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/matlab)
# `help hydroarc_mex`: the .m beside the .mex holds the help text (the MEX
# file takes precedence when called).
configure_file(hydroarc_mex.m ${PROJECT_BINARY_DIR}/matlab/hydroarc_mex.m COPYONLY)
# Installed beside the library, with the examples (not part of the CMake package).
install(TARGETS hydroarc_mex LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}/hydroarc/matlab)
install(FILES hydroarc_mex.m DESTINATION ${CMAKE_INSTALL_LIBDIR}/hydroarc/matlab)
install(DIRECTORY ${PROJECT_SOURCE_DIR}/examples/octave/
        DESTINATION ${CMAKE_INSTALL_DATADIR}/hydroarc/examples/octave)

