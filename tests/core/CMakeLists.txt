binpick_test(core_test SOURCES pose_test.cpp yaml_reader_test.cpp atomic_file_test.cpp shapes_test.cpp input_file_test.cpp LAYERS core)
