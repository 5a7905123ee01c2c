# ROS 2 build of the Vertebra interfaces: copy this folder into a colcon
# workspace's src/ and run `colcon build --packages-select vertebra_msgs`
# (see the top-level README, "ROS 2"). Vertebra's own build does not use this
# file: it translates the same .msg/.srv/.action files with rosidl's adapter
# and fastddsgen (cmake/VertebraInterfaces.cmake).
cmake_minimum_required(VERSION 3.8)
project(vertebra_msgs)

find_package(ament_cmake REQUIRED)
find_package(rosidl_default_generators REQUIRED)
find_package(builtin_interfaces REQUIRED)
find_package(unique_identifier_msgs REQUIRED)
find_package(action_msgs REQUIRED)

file(GLOB msgs RELATIVE ${CMAKE_CURRENT_SOURCE_DIR} CONFIGURE_DEPENDS msg/*.msg)
file(GLOB srvs RELATIVE ${CMAKE_CURRENT_SOURCE_DIR} CONFIGURE_DEPENDS srv/*.srv)
file(GLOB actions RELATIVE ${CMAKE_CURRENT_SOURCE_DIR} CONFIGURE_DEPENDS action/*.action)

rosidl_generate_interfaces(${PROJECT_NAME}
  ${msgs} ${srvs} ${actions}
  DEPENDENCIES builtin_interfaces unique_identifier_msgs action_msgs)

ament_export_dependencies(rosidl_default_runtime)
ament_package()
