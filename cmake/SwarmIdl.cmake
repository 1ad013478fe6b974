# swarm_generate_idl(TARGET <name> IDL <file.idl>)
#
# Runs fastddsgen on <file.idl> at build time (outputs in the build tree, never in the
# source tree) and defines a static library <name> with the generated type support.
# Consumers include "<name>/<stem>.h" and "<name>/<stem>PubSubTypes.h".
# fastddsgen 2.3 (Debian bookworm) generates <stem>.h/.cxx and <stem>PubSubTypes.h/.cxx.
find_program(FASTDDSGEN_EXECUTABLE fastddsgen REQUIRED)

function(swarm_generate_idl)
  cmake_parse_arguments(ARG "" "TARGET;IDL" "" ${ARGN})
  if(NOT ARG_TARGET OR NOT ARG_IDL)
    message(FATAL_ERROR "swarm_generate_idl: TARGET and IDL are required")
  endif()
  get_filename_component(idl_path "${ARG_IDL}" ABSOLUTE BASE_DIR "${CMAKE_CURRENT_SOURCE_DIR}")
  get_filename_component(stem "${idl_path}" NAME_WE)
  set(include_root "${CMAKE_CURRENT_BINARY_DIR}/${ARG_TARGET}_generated")
  set(out_dir "${include_root}/${ARG_TARGET}")
  set(outputs
    "${out_dir}/${stem}.h"
    "${out_dir}/${stem}.cxx"
    "${out_dir}/${stem}PubSubTypes.h"
    "${out_dir}/${stem}PubSubTypes.cxx")
  add_custom_command(
    OUTPUT ${outputs}
    COMMAND ${CMAKE_COMMAND} -E make_directory "${out_dir}"
    COMMAND ${FASTDDSGEN_EXECUTABLE} -replace -d "${out_dir}" "${idl_path}"
    DEPENDS "${idl_path}"
    COMMENT "fastddsgen ${stem}.idl -> ${ARG_TARGET}"
    VERBATIM)
  add_library(${ARG_TARGET} STATIC "${out_dir}/${stem}.cxx" "${out_dir}/${stem}PubSubTypes.cxx")
  set_target_properties(${ARG_TARGET} PROPERTIES POSITION_INDEPENDENT_CODE ON)
  target_include_directories(${ARG_TARGET} SYSTEM PUBLIC "${include_root}")
  target_link_libraries(${ARG_TARGET} PUBLIC fastrtps fastcdr)
  # Generated code is not ours to fix.
  target_compile_options(${ARG_TARGET} PRIVATE -w)
endfunction()
