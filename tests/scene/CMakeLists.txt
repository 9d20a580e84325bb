binpick_test(scene_test
  SOURCES point_cloud_io_test.cpp scan_test.cpp bin_map_test.cpp collision_world_test.cpp synthetic_bin_test.cpp
  LAYERS core calibration scene)
# The collision oracle compares against FCL primitives directly.
target_link_libraries(scene_test PRIVATE fcl)
# The octomap test writes .bt files the way other programs do.
target_include_directories(scene_test PRIVATE ${OCTOMAP_INCLUDE_DIRS})
target_link_libraries(scene_test PRIVATE octomap octomath)
