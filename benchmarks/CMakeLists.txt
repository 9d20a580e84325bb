find_package(benchmark REQUIRED)

# binpick_benchmark(NAME SOURCES... [LIBS ...]): a Google Benchmark program bench_NAME.
function(binpick_benchmark name)
  cmake_parse_arguments(B "" "" "SOURCES;LIBS" ${ARGN})
  add_executable(bench_${name} ${B_SOURCES})
  target_link_libraries(bench_${name} PRIVATE binpick benchmark::benchmark ${B_LIBS})
  target_include_directories(bench_${name} PRIVATE ${PROJECT_SOURCE_DIR}/src ${PROJECT_SOURCE_DIR}/benchmarks)
  target_compile_definitions(bench_${name} PRIVATE BINPICK_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  set_target_properties(bench_${name} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/benchmarks)
endfunction()

foreach(layer core calibration kinematics objects cell learning scene grasping planning sim bench experiment)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${layer}/CMakeLists.txt)
    add_subdirectory(${layer})
  endif()
endforeach()
