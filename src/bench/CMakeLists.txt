# Planning benchmarks on recorded scans: scan sets (binpick's format and BOP), the runner,
# its outputs (JSON, OMPL benchmark log, HTML report) and the benchmark-data generator.
binpick_module(bench
  SOURCES depth_png.cpp bop_dataset.cpp scan_set.cpp bench.cpp ompl_log.cpp bench_report.cpp bop_writer.cpp
  DEPS binpick_core binpick_objects binpick_cell binpick_learning binpick_scene binpick_grasping binpick_planning
       binpick_sim
  PRIVATE_DEPS PNG::PNG nlohmann_json::nlohmann_json yaml-cpp)
# OMPL headers only (its version, for the benchmark log).
target_include_directories(binpick_bench PRIVATE ${OMPL_INCLUDE_DIRS})
target_include_directories(binpick_bench PRIVATE ${PROJECT_BINARY_DIR}/include)

# The generator of the shipped benchmark data (not installed):
#   binpick_make_bench_data --cell robots/platform1.cell.yaml --object objects/t_part/object.yaml
#                           --out benchmarks/data/platform1 --scans 10 --seed 1
add_executable(binpick_make_bench_data make_bench_data_main.cpp)
target_link_libraries(binpick_make_bench_data PRIVATE binpick CLI11::CLI11)
target_include_directories(binpick_make_bench_data PRIVATE ${PROJECT_SOURCE_DIR}/src)
