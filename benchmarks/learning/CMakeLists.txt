binpick_benchmark(learning SOURCES learning_benchmark.cpp LIBS SQLite::SQLite3)
binpick_benchmark(fleet_store SOURCES fleet_store_benchmark.cpp LIBS binpick_test_support)
