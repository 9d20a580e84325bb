# The crash test's writer process (see experience_log_test.cpp).
add_executable(learning_crash_writer crash_writer.cpp)
target_link_libraries(learning_crash_writer PRIVATE binpick_core binpick_objects binpick_learning)
target_include_directories(learning_crash_writer PRIVATE ${PROJECT_SOURCE_DIR}/src ${PROJECT_SOURCE_DIR}/tests)

binpick_test(learning_test
  SOURCES attempt_test.cpp attempt_csv_test.cpp estimators_test.cpp experience_log_test.cpp
          learning_programs_test.cpp selection_policy_test.cpp statistics_test.cpp
  LAYERS core objects learning)
target_link_libraries(learning_test PRIVATE SQLite::SQLite3)
add_dependencies(learning_test learning_crash_writer)
target_compile_definitions(learning_test PRIVATE BINPICK_CRASH_WRITER="$<TARGET_FILE:learning_crash_writer>")

# The commands through the real executable (needs the whole build).
binpick_test(learning_cli_test SOURCES learning_cli_test.cpp LAYERS core objects learning)
add_dependencies(learning_cli_test binpick_exe)

# The experience log and the cells' outbox writer on a throwaway PostgreSQL server
# (tests/support/postgres_server.h), with a simulated cell process for the fleet test.
add_executable(learning_fleet_cell fleet_cell.cpp)
target_link_libraries(learning_fleet_cell PRIVATE binpick_core binpick_objects binpick_learning)
target_include_directories(learning_fleet_cell PRIVATE ${PROJECT_SOURCE_DIR}/src ${PROJECT_SOURCE_DIR}/tests)
binpick_test(postgres_test SOURCES postgres_log_test.cpp outbox_writer_test.cpp LAYERS core objects learning)
target_link_libraries(postgres_test PRIVATE binpick_test_support PostgreSQL::PostgreSQL SQLite::SQLite3)
add_dependencies(postgres_test learning_crash_writer learning_fleet_cell binpick_exe)
target_compile_definitions(postgres_test PRIVATE BINPICK_CRASH_WRITER="$<TARGET_FILE:learning_crash_writer>"
  BINPICK_FLEET_CELL="$<TARGET_FILE:learning_fleet_cell>")
