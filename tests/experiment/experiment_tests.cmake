# The outcome model's and the experiment runner's tests (included by CMakeLists.txt).
binpick_test(experiment_test
  SOURCES ${CMAKE_CURRENT_LIST_DIR}/grasp_hold_test.cpp ${CMAKE_CURRENT_LIST_DIR}/outcome_model_test.cpp ${CMAKE_CURRENT_LIST_DIR}/experiment_test.cpp ${CMAKE_CURRENT_LIST_DIR}/shard_test.cpp
  LAYERS core calibration kinematics objects cell learning scene grasping planning sim experiment)
