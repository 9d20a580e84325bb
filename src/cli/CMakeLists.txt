configure_file(${PROJECT_SOURCE_DIR}/include/binpick/version.h.in ${PROJECT_BINARY_DIR}/include/binpick/version.h @ONLY)
get_property(_layers GLOBAL PROPERTY BINPICK_MODULES)
binpick_module(cli
  SOURCES cli.cpp robot_commands.cpp cell_commands.cpp learning_commands.cpp
          calibration_commands.cpp scene_commands.cpp plan_commands.cpp experiment_commands.cpp
          bench_commands.cpp
  DEPS ${_layers} CLI11::CLI11 nlohmann_json::nlohmann_json)
target_include_directories(binpick_cli PUBLIC $<BUILD_INTERFACE:${PROJECT_BINARY_DIR}/include>)
target_compile_definitions(binpick_cli PRIVATE BINPICK_INSTALL_DATADIR="${CMAKE_INSTALL_FULL_DATADIR}")
