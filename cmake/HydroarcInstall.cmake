# cmake --install BUILD --prefix P: the headers (each layer's file set and the
# generated hydroarc/version.hpp), every layer's library (static; the C library
# shared), the hydroarc command line, a CMake package (find_package(hydroarc):
# hydroarc::interface, core, model, sim, config, outputs, eval, campaign, app, c) and hydroarc.pc for the
# C library.
include(GNUInstallDirs)
include(CMakePackageConfigHelpers)

set(HYDROARC_INSTALL_CMAKEDIR ${CMAKE_INSTALL_LIBDIR}/cmake/hydroarc)

install(TARGETS hydroarc_interface hydroarc_core hydroarc_model hydroarc_sim hydroarc_config
                hydroarc_outputs hydroarc_eval hydroarc_campaign hydroarc_app hydroarc_c
  EXPORT hydroarcTargets
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
  RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR}
  FILE_SET HEADERS DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(FILES ${HYDROARC_GENERATED_INCLUDE_DIR}/hydroarc/version.hpp
        DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/hydroarc)
install(TARGETS hydroarc_cli RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
# The Python package (the figures of `hydroarc plot` and the bindings): the
# installed CLI runs the installed package, never the source tree.
install(DIRECTORY ${PROJECT_SOURCE_DIR}/python/hydroarc DESTINATION ${HYDROARC_INSTALL_PYTHONDIR}
        FILES_MATCHING PATTERN "*.py" PATTERN "__pycache__" EXCLUDE)
if(TARGET hydroarc_python)
  install(TARGETS hydroarc_python LIBRARY DESTINATION ${HYDROARC_INSTALL_PYTHONDIR}/hydroarc)
endif()
install(FILES ${PROJECT_SOURCE_DIR}/share/hydroarc-completion.bash
        DESTINATION ${CMAKE_INSTALL_DATADIR}/bash-completion/completions RENAME hydroarc)

install(EXPORT hydroarcTargets NAMESPACE hydroarc:: DESTINATION ${HYDROARC_INSTALL_CMAKEDIR})
configure_package_config_file(${CMAKE_CURRENT_LIST_DIR}/hydroarcConfig.cmake.in
  ${PROJECT_BINARY_DIR}/hydroarcConfig.cmake
  INSTALL_DESTINATION ${HYDROARC_INSTALL_CMAKEDIR})
write_basic_package_version_file(${PROJECT_BINARY_DIR}/hydroarcConfigVersion.cmake
  VERSION ${PROJECT_VERSION} COMPATIBILITY SameMinorVersion)
install(FILES ${PROJECT_BINARY_DIR}/hydroarcConfig.cmake
              ${PROJECT_BINARY_DIR}/hydroarcConfigVersion.cmake
        DESTINATION ${HYDROARC_INSTALL_CMAKEDIR})

# pkg-config, for C programs: cc $(pkg-config --cflags --libs hydroarc) prog.c -lm.
# libhydroarc_c.so carries its C++ dependencies itself (the static layers, and
# libstdc++ as a NEEDED entry), so nothing private has to be listed. Written at
# install time, so that its prefix is the one installed to (--prefix P).
install(CODE "
  set(HYDROARC_PC_PREFIX \"\${CMAKE_INSTALL_PREFIX}\")
  set(HYDROARC_PC_LIBDIR \"${CMAKE_INSTALL_LIBDIR}\")
  set(HYDROARC_PC_INCLUDEDIR \"${CMAKE_INSTALL_INCLUDEDIR}\")
  set(HYDROARC_PC_VERSION \"${PROJECT_VERSION}\")
  configure_file(\"${CMAKE_CURRENT_LIST_DIR}/hydroarc.pc.in\"
                 \"${PROJECT_BINARY_DIR}/pkgconfig/hydroarc.pc\" @ONLY)")
install(FILES ${PROJECT_BINARY_DIR}/pkgconfig/hydroarc.pc
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/pkgconfig)
