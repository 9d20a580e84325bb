find_package(GTest REQUIRED)
include(GoogleTest)

# binpick_test(NAME SOURCES... [LAYERS layer...]): one GoogleTest program per layer.
# With LAYERS it links just those layers' object libraries (list every layer needed,
# lower ones included), so a layer's tests build without the layers above it; without,
# it links the whole shared library. Internal headers (src/) are visible.
function(binpick_test name)
  cmake_parse_arguments(T "" "" "SOURCES;LAYERS" ${ARGN})
  add_executable(${name} ${T_SOURCES} ${T_UNPARSED_ARGUMENTS})
  if(T_LAYERS)
    foreach(l IN LISTS T_LAYERS)
      target_link_libraries(${name} PRIVATE binpick_${l})
    endforeach()
  else()
    target_link_libraries(${name} PRIVATE binpick)
  endif()
  target_link_libraries(${name} PRIVATE GTest::gtest GTest::gmock GTest::gtest_main
    yaml-cpp nlohmann_json::nlohmann_json CLI11::CLI11 Threads::Threads)
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR}/src ${PROJECT_SOURCE_DIR}/tests)
  target_compile_definitions(${name} PRIVATE
    BINPICK_SOURCE_DIR="${PROJECT_SOURCE_DIR}" BINPICK_BINARY_DIR="${PROJECT_BINARY_DIR}"
    BINPICK_EXE="$<TARGET_FILE:binpick_exe>")
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 120 PROPERTIES TIMEOUT 300)
endfunction()

foreach(layer core calibration kinematics objects cell learning scene grasping planning sim bench experiment cli consumer fuzz)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${layer}/CMakeLists.txt)
    add_subdirectory(${layer})
  endif()
endforeach()
