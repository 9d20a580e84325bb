binpick_module(learning
  SOURCES attempt.cpp attempt_csv.cpp estimators.cpp experience_log.cpp learning_programs.cpp log_backend.cpp
          outbox_writer.cpp postgres_log.cpp priority_set_follower.cpp selection_policy.cpp sqlite_log.cpp statistics.cpp
  DEPS binpick_core binpick_objects
  PRIVATE_DEPS SQLite::SQLite3 PostgreSQL::PostgreSQL nlohmann_json::nlohmann_json)
