# ROS 2 on the wire (issue 24): the ROS 2 message types as IDL written from the ROS 2 .msg files
# (idl/), C++ generated from them by fastddsgen at build time, and the DDS robot and cell server
# on Fast DDS 2.9. Not exported: a consumer of the installed package has no generated types.
find_package(fastcdr REQUIRED)
find_package(fastrtps REQUIRED)
find_program(FASTDDSGEN fastddsgen REQUIRED)

set(idl_dir ${CMAKE_CURRENT_SOURCE_DIR}/idl)
set(gen_dir ${CMAKE_CURRENT_BINARY_DIR}/generated)
# package -> its messages (idl/<package>/msg/<message>.idl)
set(ros2_packages builtin_interfaces std_msgs geometry_msgs sensor_msgs tf2_msgs rosgraph_msgs
                  maintbot_msgs)
set(msgs_builtin_interfaces Time)
set(msgs_std_msgs Header String MultiArrayDimension MultiArrayLayout Float64MultiArray)
set(msgs_geometry_msgs Vector3 Quaternion Wrench WrenchStamped Twist TwistStamped Transform
                       TransformStamped)
set(msgs_sensor_msgs JointState Image RegionOfInterest CameraInfo)
set(msgs_tf2_msgs TFMessage)
set(msgs_rosgraph_msgs Clock)
set(msgs_maintbot_msgs CellStep)

# One fastddsgen run per package into generated/<package>/msg (it also writes the files a
# package's IDL includes there; only the package's own are compiled).
set(generated_sources "")
set(idl_files "")
set(gen_commands "")
foreach(package IN LISTS ros2_packages)
  set(package_idl "")
  foreach(msg IN LISTS msgs_${package})
    list(APPEND package_idl ${idl_dir}/${package}/msg/${msg}.idl)
    list(APPEND generated_sources ${gen_dir}/${package}/msg/${msg}.cxx
                                  ${gen_dir}/${package}/msg/${msg}PubSubTypes.cxx)
  endforeach()
  list(APPEND idl_files ${package_idl})
  list(APPEND gen_commands
       COMMAND ${CMAKE_COMMAND} -E make_directory ${gen_dir}/${package}/msg
       COMMAND ${FASTDDSGEN} -replace -d ${gen_dir}/${package}/msg -I ${idl_dir} ${package_idl})
endforeach()
set(generated_headers "")
foreach(source IN LISTS generated_sources)
  string(REGEX REPLACE "\\.cxx$" ".h" header ${source})
  list(APPEND generated_headers ${header})
endforeach()
add_custom_command(OUTPUT ${generated_sources} ${generated_headers}
                   ${gen_commands}
                   DEPENDS ${idl_files}
                   WORKING_DIRECTORY ${idl_dir}
                   COMMENT "fastddsgen: ROS 2 message types"
                   VERBATIM)

# Generated code: not project code, so no -Werror; its headers are system headers to us.
add_library(maintbot_ros2_msgs STATIC ${generated_sources})
target_include_directories(maintbot_ros2_msgs SYSTEM PUBLIC ${gen_dir})
target_link_libraries(maintbot_ros2_msgs PUBLIC fastrtps fastcdr)
set_target_properties(maintbot_ros2_msgs PROPERTIES POSITION_INDEPENDENT_CODE ON)

maintbot_module(ros2 NO_EXPORT
  SOURCES participant.cpp cell_info.cpp tool_messages.cpp frames.cpp dds_robot.cpp cell_server.cpp
  DEPS maintbot::robot maintbot::core nlohmann_json::nlohmann_json
  PRIVATE_DEPS maintbot_ros2_msgs fmt::fmt spdlog::spdlog Threads::Threads)
maintbot_module_tests(ros2 DEPS maintbot_ros2_msgs)
