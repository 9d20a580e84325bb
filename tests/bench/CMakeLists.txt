binpick_test(bench_test SOURCES bop_dataset_test.cpp bench_test.cpp
  LAYERS core calibration kinematics objects cell learning scene grasping planning sim bench)
binpick_test(bench_cli_test SOURCES bench_cli_test.cpp)
