# ROS 2 (ament) build of irpos_msgs, for a colcon workspace. Not part of irpos's own build:
# irpos generates its DDS code from the .idl files with fastddsgen (service/dds/).
# Only the .msg files are listed: rosidl turns them into IDL equal to the .idl files here.
cmake_minimum_required(VERSION 3.16)
project(irpos_msgs)

find_package(ament_cmake REQUIRED)
find_package(rosidl_default_generators REQUIRED)
find_package(builtin_interfaces REQUIRED)
find_package(std_msgs REQUIRED)
find_package(geometry_msgs REQUIRED)

rosidl_generate_interfaces(${PROJECT_NAME}
  msg/Fix.msg
  msg/Status.msg
  msg/CanStatus.msg
  msg/BodyState.msg
  msg/LedSet.msg
  msg/SiteMap.msg
  DEPENDENCIES builtin_interfaces std_msgs geometry_msgs)

ament_export_dependencies(rosidl_default_runtime)
ament_package()
