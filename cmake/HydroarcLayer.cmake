# hydroarc_layer(NAME KIND SOURCES ... LINK ... PRIVATE_LINK ...)
# One layer of the library: target hydroarc_<NAME>, alias hydroarc::<NAME>,
# public headers = the folder's include/ tree (a header file set, installed
# and, with VERIFY, each header compiled on its own against only what the
# layer links: a header that reaches into a layer it does not link fails).
function(hydroarc_layer name kind)
  cmake_parse_arguments(L "VERIFY" "" "SOURCES;LINK;PRIVATE_LINK" ${ARGN})
  set(target hydroarc_${name})
  file(GLOB_RECURSE headers CONFIGURE_DEPENDS
       ${CMAKE_CURRENT_SOURCE_DIR}/include/*.hpp ${CMAKE_CURRENT_SOURCE_DIR}/include/*.h)
  if(kind STREQUAL "INTERFACE")
    add_library(${target} INTERFACE)
    target_sources(${target} INTERFACE FILE_SET HEADERS
                   BASE_DIRS ${CMAKE_CURRENT_SOURCE_DIR}/include FILES ${headers})
    target_link_libraries(${target} INTERFACE ${L_LINK})
  else()
    add_library(${target} ${kind} ${L_SOURCES})
    target_sources(${target} PUBLIC FILE_SET HEADERS
                   BASE_DIRS ${CMAKE_CURRENT_SOURCE_DIR}/include FILES ${headers})
    target_link_libraries(${target} PUBLIC ${L_LINK} PRIVATE ${L_PRIVATE_LINK})
    target_compile_options(${target} PRIVATE ${HYDROARC_WARNINGS})
  endif()
  add_library(hydroarc::${name} ALIAS ${target})
  set_target_properties(${target} PROPERTIES EXPORT_NAME ${name})
  if(L_VERIFY)
    set_target_properties(${target} PROPERTIES VERIFY_INTERFACE_HEADER_SETS ON)
  endif()
endfunction()
