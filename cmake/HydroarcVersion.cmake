# hydroarc/version.hpp, generated into the build tree: the one version of the
# project (project(VERSION) above) and, when the source tree is a git checkout,
# its commit (git rev-parse --short HEAD at configure time; "" otherwise, e.g.
# for a tarball or when git refuses the repository). On hydroarc::interface's
# include path in the build, installed beside the other headers.
set(HYDROARC_COMMIT "")
find_package(Git QUIET)
if(GIT_FOUND)
  execute_process(COMMAND ${GIT_EXECUTABLE} rev-parse --show-toplevel
                  WORKING_DIRECTORY ${PROJECT_SOURCE_DIR}
                  RESULT_VARIABLE _hy_rc OUTPUT_VARIABLE _hy_top
                  OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
  # Only this tree's own repository, not one that happens to contain it.
  if(_hy_rc EQUAL 0)
    file(REAL_PATH "${_hy_top}" _hy_top)
    file(REAL_PATH "${PROJECT_SOURCE_DIR}" _hy_src)
  endif()
  if(_hy_rc EQUAL 0 AND _hy_top STREQUAL _hy_src)
    execute_process(COMMAND ${GIT_EXECUTABLE} rev-parse --short HEAD
                    WORKING_DIRECTORY ${PROJECT_SOURCE_DIR}
                    RESULT_VARIABLE _hy_rc OUTPUT_VARIABLE _hy_commit
                    OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
    if(_hy_rc EQUAL 0)
      set(HYDROARC_COMMIT "${_hy_commit}")
      # Re-run this when HEAD moves (a commit, a checkout), so the recorded
      # commit does not go stale in an existing build tree.
      execute_process(COMMAND ${GIT_EXECUTABLE} symbolic-ref -q HEAD
                      WORKING_DIRECTORY ${PROJECT_SOURCE_DIR}
                      OUTPUT_VARIABLE _hy_ref OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
      foreach(_hy_path HEAD ${_hy_ref} packed-refs)
        execute_process(COMMAND ${GIT_EXECUTABLE} rev-parse --git-path ${_hy_path}
                        WORKING_DIRECTORY ${PROJECT_SOURCE_DIR}
                        OUTPUT_VARIABLE _hy_file OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
        if(_hy_file)
          file(REAL_PATH "${_hy_file}" _hy_file BASE_DIRECTORY ${PROJECT_SOURCE_DIR})
          if(EXISTS "${_hy_file}")
            set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS "${_hy_file}")
          endif()
        endif()
      endforeach()
    endif()
  endif()
endif()
message(STATUS "hydroarc ${PROJECT_VERSION}, commit '${HYDROARC_COMMIT}'")

set(HYDROARC_GENERATED_INCLUDE_DIR ${PROJECT_BINARY_DIR}/generated/include)
configure_file(${CMAKE_CURRENT_LIST_DIR}/version.hpp.in
               ${HYDROARC_GENERATED_INCLUDE_DIR}/hydroarc/version.hpp @ONLY)
target_include_directories(hydroarc_interface INTERFACE
                           $<BUILD_INTERFACE:${HYDROARC_GENERATED_INCLUDE_DIR}>)
