# A tiny program that embeds binpick the way a cell integrator would.
cmake_minimum_required(VERSION 3.22)
project(binpick_consumer LANGUAGES CXX)
find_package(binpick 0.1 REQUIRED)
if(NOT EXISTS "${binpick_DATA_DIR}/robots/platform1.cell.yaml")
  message(FATAL_ERROR "binpick_DATA_DIR (${binpick_DATA_DIR}) holds no robots/platform1.cell.yaml")
endif()
add_executable(consumer main.cpp)
target_link_libraries(consumer PRIVATE binpick::binpick)

# The pick-planner embedding example of tests/planning, built here against the
# installed package as a cell integrator would build it.
if(EMBEDDING_EXAMPLE)
  add_executable(embedding_example ${EMBEDDING_EXAMPLE})
  target_link_libraries(embedding_example PRIVATE binpick::binpick)
endif()
