# The fuzz targets' entry points (fuzz_targets.cpp). The test suite replays the committed
# corpus and regression inputs through them; with BINPICK_FUZZ (./x fuzz, clang-14) the
# same entry points become one libFuzzer program, binpick_fuzz.
binpick_test(fuzz_replay_test SOURCES replay_test.cpp fuzz_targets.cpp)
target_link_libraries(fuzz_replay_test PRIVATE binpick)

if(BINPICK_FUZZ)
  add_executable(binpick_fuzz fuzz_main.cpp fuzz_targets.cpp)
  target_link_libraries(binpick_fuzz PRIVATE binpick nlohmann_json::nlohmann_json yaml-cpp)
  target_link_options(binpick_fuzz PRIVATE -fsanitize=fuzzer)
  target_include_directories(binpick_fuzz PRIVATE ${PROJECT_SOURCE_DIR}/src ${PROJECT_SOURCE_DIR}/tests/fuzz)
  target_compile_definitions(binpick_fuzz PRIVATE BINPICK_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
endif()
