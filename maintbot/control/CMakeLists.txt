maintbot_module(control
  SOURCES
    control_status.cpp
    limits.cpp
    position_controller.cpp
    admittance_controller.cpp
    ibvs_controller.cpp
    differential_ik.cpp
    safety_filter.cpp
    switching_controller.cpp
    safety_monitor.cpp
  DEPS maintbot::core)
maintbot_module_tests(control)
