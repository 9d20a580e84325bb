binpick_module(sim
  SOURCES part_shapes.cpp stable_pose.cpp pile_simulator.cpp depth_renderer.cpp simulated_scanner.cpp
          pose_estimator_model.cpp scan_dataset.cpp calibration_routine.cpp
  DEPS binpick_core binpick_calibration binpick_objects binpick_cell binpick_scene binpick_grasping binpick_planning
  PRIVATE_DEPS ${BULLET_LIBRARIES})
# Bullet's headers as system headers: they are not -Wall -Wextra clean.
target_include_directories(binpick_sim SYSTEM PRIVATE ${BULLET_INCLUDE_DIRS})

# The generator of simulated scan datasets for the planning benchmarks (not installed).
add_executable(binpick_make_scans make_scans_main.cpp)
target_link_libraries(binpick_make_scans PRIVATE binpick_sim binpick_planning binpick_grasping binpick_learning
  binpick_scene binpick_cell binpick_kinematics binpick_calibration binpick_objects binpick_core CLI11::CLI11)
