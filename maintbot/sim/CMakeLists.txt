find_package(mujoco REQUIRED)
find_package(OpenGL REQUIRED COMPONENTS EGL)

maintbot_module(sim
  SOURCES mujoco_support.cpp arm_kinematics.cpp joint_cascade.cpp cell.cpp cell_bores.cpp cell_tools.cpp
          simulated_robot.cpp tools.cpp threads.cpp sensors.cpp snapshot.cpp ground_truth.cpp
          egl_context.cpp rgbd_renderer.cpp video_renderer.cpp fault_injection.cpp replay_recorder.cpp
          urdf_arm.cpp arm_drives.cpp
  DEPS maintbot::robot maintbot::model maintbot::control maintbot::motion
  PRIVATE_DEPS mujoco::mujoco OpenGL::EGL fmt::fmt spdlog::spdlog yaml-cpp)
# MuJoCo is private to sim (detail/ headers, not installed): only its own tests see it.
maintbot_module_tests(sim DEPS mujoco::mujoco)
