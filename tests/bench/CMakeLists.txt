binpick_test(bench_test SOURCES bop_dataset_test.cpp bench_test.cpp
  LAYERS core calibration kinematics objects cell learning scene grasping planning sim bench)
binpick_test(bench_cli_test SOURCES bench_cli_test.cpp)

# The report rendered in Debian's headless Chromium; skipped (77) only without chromium.
add_test(NAME bench_report_browser
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/bench_report_browser_test.sh $<TARGET_FILE:binpick_exe> ${PROJECT_SOURCE_DIR}
          ${CMAKE_CURRENT_BINARY_DIR}/report_browser)
set_tests_properties(bench_report_browser PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 240)
