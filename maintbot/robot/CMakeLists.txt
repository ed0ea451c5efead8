# Robots from files: urdfdom (Debian liburdfdom-dev) reads URDF; its model target brings
# console_bridge and TinyXML, which the reader uses for located errors.
find_package(urdfdom REQUIRED CONFIG)

maintbot_module(robot
  SOURCES kinematics.cpp robot_interface.cpp inverse_kinematics.cpp robot_description.cpp
          urdf_reader.cpp
  DEPS maintbot::core Eigen3::Eigen
  PRIVATE_DEPS urdfdom::urdfdom_model fmt::fmt)
maintbot_module_tests(robot)
