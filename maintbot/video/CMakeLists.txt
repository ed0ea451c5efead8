# MP4 encoding with Debian's FFmpeg (issue 22); linked only into the command-line tool.
find_package(PkgConfig REQUIRED)
pkg_check_modules(LIBAV REQUIRED IMPORTED_TARGET libavcodec libavformat libavutil libswscale)
maintbot_module(video
  SOURCES mp4_writer.cpp
  DEPS maintbot::sim
  PRIVATE_DEPS PkgConfig::LIBAV
  NO_EXPORT)
maintbot_module_tests(video)
