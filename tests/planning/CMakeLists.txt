binpick_test(planning_test SOURCES trajectory_test.cpp grasp_planner_test.cpp transfer_roadmap_test.cpp pick_planner_test.cpp place_test.cpp
  vendor_robot_test.cpp calibration_stations_test.cpp
  LAYERS core calibration kinematics objects cell scene grasping learning planning)
target_link_libraries(planning_test PRIVATE binpick_test_support)

# The embedding example: public headers only, linked against the shared library as an
# embedding program would be (the installed-package build lives in tests/consumer/).
add_executable(planning_embedding_example embedding_example.cpp)
target_link_libraries(planning_embedding_example PRIVATE binpick::binpick)
add_test(NAME planning_embedding_example
  COMMAND planning_embedding_example ${PROJECT_SOURCE_DIR}/robots/platform1.cell.yaml
          ${PROJECT_SOURCE_DIR}/objects/t_part/object.yaml)

# binpick plan, end to end through the executable.
binpick_test(planning_cli_test SOURCES plan_cli_test.cpp
  LAYERS core calibration kinematics objects cell scene)
add_dependencies(planning_cli_test binpick_exe)
