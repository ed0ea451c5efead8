find_package(octomap REQUIRED)

maintbot_module(perception
  SOURCES point_cloud.cpp voxel_map.cpp next_best_view.cpp shape_surface.cpp localization.cpp
          fusion.cpp view_pose.cpp relocalization.cpp work_piece_offset.cpp
  DEPS maintbot::model maintbot::robot ${OCTOMAP_LIBRARIES})
# Third-party headers as SYSTEM so -Werror stays on project code only.
target_include_directories(maintbot_perception SYSTEM PUBLIC ${OCTOMAP_INCLUDE_DIRS})
maintbot_module_tests(perception DEPS maintbot::sim)
