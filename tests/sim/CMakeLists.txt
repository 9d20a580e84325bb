binpick_test(sim_test SOURCES pile_simulator_test.cpp simulated_scanner_test.cpp pose_estimator_model_test.cpp scan_dataset_test.cpp depth_renderer_test.cpp
  calibration_routine_test.cpp scan_calibration_test.cpp
  LAYERS core calibration kinematics objects cell learning scene grasping planning sim)
