binpick_module(scene
  SOURCES point_cloud_io.cpp scan.cpp bin_map.cpp collision_world.cpp synthetic_bin.cpp scan_calibration.cpp
  DEPS binpick_core binpick_calibration
  PRIVATE_DEPS Open3D::Open3D fcl octomap octomath Threads::Threads)
target_include_directories(binpick_scene PRIVATE ${OCTOMAP_INCLUDE_DIRS})
