binpick_benchmark(bench SOURCES bench_benchmark.cpp)
