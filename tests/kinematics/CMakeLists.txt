binpick_test(kinematics_test
  SOURCES kinematic_chain_test.cpp link_geometry_test.cpp opw_test.cpp numeric_ik_test.cpp robot_check_test.cpp
  LAYERS core kinematics)
target_link_libraries(kinematics_test PRIVATE binpick_test_support)
# The command line needs the whole library (every layer), hence a separate program.
binpick_test(kinematics_cli_test SOURCES robot_cli_test.cpp)
