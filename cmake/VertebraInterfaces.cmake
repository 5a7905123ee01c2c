# vertebra_interfaces(<out_sources_var> OUTPUT_DIR <dir> PACKAGES <package dir>...)
#
# Generates the DDS type support of ROS 2 interface packages at build time:
#  1. tools/interfaces/translate-interfaces.py translates every msg/*.msg,
#     srv/*.srv and action/*.action of each package to IDL with rosidl's adapter
#     (Debian python3-rosidl), as a ROS 2 build does, into <OUTPUT_DIR>/idl;
#  2. fastddsgen -typeros2 compiles each IDL file: C++ classes
#     <pkg>::<msg|srv|action>::<Name> (e.g. vertebra_msgs::srv::Plan_Request)
#     whose DDS type names are the ones rmw_fastrtps uses on the wire
#     ("vertebra_msgs::srv::dds_::Plan_Request_"), into
#     <OUTPUT_DIR>/<pkg>/<kind>/<Name>{,PubSubTypes}.{h,cxx}; include them as
#     "vertebra_msgs/srv/PlanPubSubTypes.h" with <OUTPUT_DIR> on the include path.
# No TypeObjects are generated (-typeobject is not used): nothing here uses
# DDS-SQL content filters, and without them the generated constructors do no
# TypeObject registration. Nothing generated is written to the source tree.
function(vertebra_interfaces out_var)
  cmake_parse_arguments(ARG "" "OUTPUT_DIR" "PACKAGES" ${ARGN})
  set(idl_root ${ARG_OUTPUT_DIR}/idl)
  set(translator ${PROJECT_SOURCE_DIR}/tools/interfaces/translate-interfaces.py)
  set(idls)
  set(outputs)
  set(sources)
  set(inputs)
  set(commands)
  foreach(package_dir ${ARG_PACKAGES})
    get_filename_component(package ${package_dir} NAME)
    foreach(kind msg srv action)
      file(GLOB files CONFIGURE_DEPENDS ${package_dir}/${kind}/*.${kind})
      foreach(f ${files})
        get_filename_component(stem ${f} NAME_WE)
        list(APPEND inputs ${f})
        set(idl ${idl_root}/${package}/${kind}/${stem}.idl)
        list(APPEND idls ${idl})
        set(dir ${ARG_OUTPUT_DIR}/${package}/${kind})
        foreach(suffix "" PubSubTypes)
          list(APPEND outputs ${dir}/${stem}${suffix}.h ${dir}/${stem}${suffix}.cxx)
          list(APPEND sources ${dir}/${stem}${suffix}.cxx)
        endforeach()
        file(MAKE_DIRECTORY ${dir})
        # fastddsgen also writes the files of every IDL a file includes into
        # its output directory; those copies are never compiled (the includes
        # resolve to <OUTPUT_DIR>/<pkg>/<kind>/). One command runs them all in
        # turn, so that no two runs write the same file at once.
        list(APPEND commands COMMAND ${CMAKE_COMMAND} -E chdir ${dir}
             ${FASTDDSGEN_EXECUTABLE} -typeros2 -replace -cs -I ${idl_root} -d ${dir} ${idl})
      endforeach()
    endforeach()
  endforeach()
  add_custom_command(
    OUTPUT ${outputs}
    COMMAND ${VERTEBRA_ROSIDL_PYTHON} ${translator} ${idl_root} ${ARG_PACKAGES}
    ${commands}
    DEPENDS ${inputs} ${translator}
    COMMENT "rosidl adapter + fastddsgen: type support for ${ARG_PACKAGES}"
    VERBATIM)
  set_source_files_properties(${sources} PROPERTIES GENERATED TRUE)
  set(${out_var} ${sources} PARENT_SCOPE)
endfunction()
