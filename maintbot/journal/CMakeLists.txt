find_package(SQLite3 REQUIRED)

# The execution journal: an adapter at the edge (SQLite), after the trial it records.
maintbot_module(journal
  SOURCES sqlite.cpp codec.cpp journal.cpp
  DEPS maintbot::experiments nlohmann_json::nlohmann_json
  PRIVATE_DEPS SQLite::SQLite3 fmt::fmt)
maintbot_module_tests(journal DEPS maintbot::report maintbot::model SQLite::SQLite3)
