cmake_minimum_required(VERSION 3.22)
project(binpick VERSION 0.1.0 LANGUAGES CXX C)

# binpick: pick planner and learner for an industrial bin-picking cell.
# Each folder under src/ is one layer, built as its own object library; a layer links
# only the layers below it, so the link graph is the architecture drawing:
#
#   core <- calibration, kinematics <- cell <- scene <- grasping <- planning <- sim
#   core <- objects (grasp databases) ------^
#   core <- learning      core <- calibration       cli on top of all
#
# All layers are linked into one shared library, binpick::binpick, and the CLI.

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

option(BINPICK_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(BINPICK_TSAN "Build with ThreadSanitizer (./x test --tsan)" OFF)
set(BINPICK_TOP_LEVEL OFF)
if(CMAKE_CURRENT_SOURCE_DIR STREQUAL CMAKE_SOURCE_DIR)
  set(BINPICK_TOP_LEVEL ON)
endif()
option(BINPICK_BUILD_TESTS "Build the test suite" ${BINPICK_TOP_LEVEL})
option(BINPICK_BUILD_BENCHMARKS "Build the Google Benchmark programs" ${BINPICK_TOP_LEVEL})

add_compile_options(-Wall -Wextra)
if(BINPICK_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()
if(BINPICK_TSAN)
  if(BINPICK_SANITIZE)
    message(FATAL_ERROR "BINPICK_TSAN and BINPICK_SANITIZE exclude each other: one sanitizer per build folder")
  endif()
  add_compile_options(-fsanitize=thread -fno-omit-frame-pointer)
  add_link_options(-fsanitize=thread)
endif()
# ./x fuzz: the library instrumented for libFuzzer's coverage (clang only), plus the
# fuzz program tests/fuzz/binpick_fuzz.
option(BINPICK_FUZZ "Build the libFuzzer program (clang-14; ./x fuzz)" OFF)
if(BINPICK_FUZZ)
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()

include(GNUInstallDirs)

# --- Dependencies: all Debian packages, installed by ./x (see third_party_notes/) ----
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(yaml-cpp REQUIRED)
find_package(urdfdom REQUIRED)
find_package(CLI11 REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(SQLite3 REQUIRED)
find_package(PostgreSQL 13 REQUIRED)  # libpq: the fleet's experience store (libpq-dev)
find_package(Ceres 2.1 REQUIRED)
find_package(fcl 0.7 REQUIRED)
find_package(octomap 1.9 REQUIRED)
find_package(ompl 1.5 REQUIRED)
find_package(Open3D REQUIRED)  # 0.16 in Debian 12; its version file accepts exact matches only
find_package(assimp 5.2 REQUIRED)  # URDF collision meshes (STL, COLLADA, OBJ)
# CMake's FindBullet module: Debian's float build. Its config-mode file also offers a
# -float64 variant that needs -DBT_USE_DOUBLE_PRECISION; switching would change the ABI.
find_package(Bullet REQUIRED)
find_package(PNG REQUIRED)
# TinyXML ships no CMake package in Debian; urdfdom depends on it and binpick uses it to
# name the line of a URDF syntax error.
find_path(TINYXML_INCLUDE_DIR tinyxml.h REQUIRED)
find_library(TINYXML_LIBRARY tinyxml REQUIRED)
find_package(Threads REQUIRED)

# Where the bundled data lives, so that tests and the demo find robots/ and objects/.
set(BINPICK_SOURCE_DATA_DIR "${CMAKE_CURRENT_SOURCE_DIR}")

# binpick_module(NAME SOURCES... [DEPS ...]) : one layer as an object library.
function(binpick_module name)
  cmake_parse_arguments(M "" "" "SOURCES;DEPS;PRIVATE_DEPS" ${ARGN})
  add_library(binpick_${name} OBJECT ${M_SOURCES})
  target_include_directories(binpick_${name} PUBLIC
    $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include>
    $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/src>)
  target_compile_features(binpick_${name} PUBLIC cxx_std_17)
  target_link_libraries(binpick_${name} PUBLIC ${M_DEPS} PRIVATE ${M_PRIVATE_DEPS})
  set_property(GLOBAL APPEND PROPERTY BINPICK_MODULES binpick_${name})
endfunction()

add_subdirectory(src)

# Test fixtures shared by the tests and the benchmarks (a vendor-style robot package, a
# throwaway PostgreSQL server).
# Headers only against binpick: the program that links it provides the library.
if(BINPICK_BUILD_TESTS OR BINPICK_BUILD_BENCHMARKS)
  add_library(binpick_test_support STATIC tests/support/vendor_robot.cpp tests/support/postgres_server.cpp)
  target_include_directories(binpick_test_support PUBLIC ${PROJECT_SOURCE_DIR}/include ${PROJECT_SOURCE_DIR}/tests)
  target_link_libraries(binpick_test_support PUBLIC Eigen3::Eigen PostgreSQL::PostgreSQL)
  target_compile_features(binpick_test_support PUBLIC cxx_std_17)
endif()

if(BINPICK_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(BINPICK_BUILD_BENCHMARKS)
  add_subdirectory(benchmarks)
endif()
