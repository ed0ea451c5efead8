find_package(mujoco REQUIRED)
find_package(OpenGL REQUIRED COMPONENTS EGL)

maintbot_module(sim
  SOURCES mujoco_support.cpp arm_kinematics.cpp joint_cascade.cpp cell.cpp simulated_robot.cpp
          egl_context.cpp rgbd_renderer.cpp video_renderer.cpp fault_injection.cpp replay_recorder.cpp
  DEPS maintbot::robot maintbot::model maintbot::control mujoco::mujoco
  PRIVATE_DEPS OpenGL::EGL fmt::fmt spdlog::spdlog)
maintbot_module_tests(sim)
