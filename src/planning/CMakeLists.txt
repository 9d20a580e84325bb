# OMPL's CMake config (Debian 12, 1.5.2) gives variables, not targets.
binpick_module(planning
  SOURCES trajectory.cpp sweep_bounds.cpp ompl_planning.cpp leg_planning.cpp transfer_roadmap.cpp grasp_planner.cpp pick_planner.cpp trajectory_json.cpp
          calibration_stations.cpp
  DEPS binpick_core binpick_calibration binpick_kinematics binpick_objects binpick_cell binpick_scene binpick_grasping binpick_learning
  PRIVATE_DEPS ${OMPL_LIBRARIES} nlohmann_json::nlohmann_json)
target_include_directories(binpick_planning PRIVATE ${OMPL_INCLUDE_DIRS})
