maintbot_module(experiments
  SOURCES metrics.cpp trial_guard.cpp lower_bound.cpp
          survey.cpp variant.cpp faults.cpp trial.cpp trial_stages.cpp trial_score.cpp trial_replay.cpp
          remote_trial.cpp
          campaign.cpp shard.cpp
          record_json.cpp
  DEPS maintbot::execution maintbot::skills maintbot::control maintbot::robot maintbot::perception maintbot::motion
       nlohmann_json::nlohmann_json fmt::fmt
  PRIVATE_DEPS maintbot::planning maintbot::sim spdlog::spdlog yaml-cpp Threads::Threads)
maintbot_module_tests(experiments DEPS maintbot::sim)
