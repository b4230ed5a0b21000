<?xml version="1.0"?>
<?xml-model href="http://download.ros.org/schema/package_format3.xsd" schematypens="http://www.w3.org/2001/XMLSchema"?>
<!-- ROS 2 interface package for irpos's own messages. Copy or symlink idl/irpos_msgs into a
     colcon workspace's src/; not built by irpos's own CMake. -->
<package format="3">
  <name>irpos_msgs</name>
  <version>0.1.0</version>
  <description>Messages of the irpos indoor positioning service (Fix, Status, CanStatus)</description>
  <maintainer email="irpos@example.invalid">irpos</maintainer>
  <license>TBD</license>

  <buildtool_depend>ament_cmake</buildtool_depend>
  <buildtool_depend>rosidl_default_generators</buildtool_depend>
  <depend>builtin_interfaces</depend>
  <depend>std_msgs</depend>
  <depend>geometry_msgs</depend>
  <exec_depend>rosidl_default_runtime</exec_depend>
  <member_of_group>rosidl_interface_packages</member_of_group>

  <export>
    <build_type>ament_cmake</build_type>
  </export>
</package>
