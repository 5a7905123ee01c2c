# vertebra_fastddsgen(<out_sources_var> OUTPUT_DIR <dir> IDL_DIR <dir> IDLS <file>...)
#
# Runs fastddsgen at build time on each IDL file into OUTPUT_DIR and returns
# the generated .cxx files in <out_sources_var>. For an IDL file X.idl,
# fastddsgen 2.3 writes X.h/.cxx (types), XPubSubTypes.h/.cxx (TopicDataType)
# and, with -typeobject, XTypeObject.h/.cxx (the TypeObject that Fast DDS's
# DDS-SQL content filter needs to resolve field names).
#
# -typeros2 is NOT used: the IDL spells out the ROS 2 names (module dds_,
# trailing '_'), and -typeros2 would mangle them a second time
# ("vertebra::srv::dds_::dds_::Echo_Request__").
# The types' constructors do not register TypeObjects (see
# VertebraStripTypeRegistration.cmake): Node::Create registers them once.
# Nothing generated is ever written to the source tree.
set(VERTEBRA_STRIP_TYPE_REGISTRATION ${CMAKE_CURRENT_LIST_DIR}/VertebraStripTypeRegistration.cmake)

function(vertebra_fastddsgen out_var)
  cmake_parse_arguments(ARG "" "OUTPUT_DIR;IDL_DIR" "IDLS" ${ARGN})
  file(MAKE_DIRECTORY ${ARG_OUTPUT_DIR})
  # One rule runs fastddsgen on every IDL file in turn: fastddsgen also
  # regenerates the files of every IDL a file includes, so parallel runs would
  # overwrite each other's (and the stripped) outputs.
  set(all_sources)
  set(outputs)
  set(type_sources)
  set(commands)
  foreach(idl ${ARG_IDLS})
    get_filename_component(stem ${idl} NAME_WE)
    foreach(suffix "" PubSubTypes TypeObject)
      list(APPEND outputs ${ARG_OUTPUT_DIR}/${stem}${suffix}.h ${ARG_OUTPUT_DIR}/${stem}${suffix}.cxx)
      list(APPEND all_sources ${ARG_OUTPUT_DIR}/${stem}${suffix}.cxx)
    endforeach()
    list(APPEND type_sources ${ARG_OUTPUT_DIR}/${stem}.cxx)
    # A working directory per IDL for the preprocessor's temporary files.
    set(work_dir ${ARG_OUTPUT_DIR}/.fastddsgen-${stem})
    file(MAKE_DIRECTORY ${work_dir})
    list(APPEND commands COMMAND ${CMAKE_COMMAND} -E chdir ${work_dir}
         ${FASTDDSGEN_EXECUTABLE} -typeobject -replace -cs -I ${ARG_IDL_DIR} -d ${ARG_OUTPUT_DIR} ${idl})
  endforeach()
  string(REPLACE ";" "|" type_sources_arg "${type_sources}")
  add_custom_command(
    OUTPUT ${outputs}
    ${commands}
    COMMAND ${CMAKE_COMMAND} -DFILES=${type_sources_arg} -P ${VERTEBRA_STRIP_TYPE_REGISTRATION}
    DEPENDS ${ARG_IDLS} ${VERTEBRA_STRIP_TYPE_REGISTRATION}
    COMMENT "fastddsgen: type support for ${ARG_IDL_DIR}/*.idl"
    VERBATIM)
  set_source_files_properties(${all_sources} PROPERTIES GENERATED TRUE)
  set(${out_var} ${all_sources} PARENT_SCOPE)
endfunction()
