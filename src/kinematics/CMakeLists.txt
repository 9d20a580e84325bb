binpick_module(kinematics
  SOURCES kinematic_chain.cpp link_geometry.cpp srdf.cpp joint_variants.cpp opw.cpp numeric_ik.cpp ik_solver.cpp robot_check.cpp
  DEPS binpick_core Eigen3::Eigen
  PRIVATE_DEPS urdfdom::urdfdom_model ${TINYXML_LIBRARY} nlohmann_json::nlohmann_json assimp::assimp Open3D::Open3D)
target_include_directories(binpick_kinematics PRIVATE ${TINYXML_INCLUDE_DIR})
# tinyxml (libtinyxml-dev, pulled in by liburdfdom-dev) only to name the line of an XML
# syntax error, which urdfdom's message leaves out.
# assimp reads URDF collision meshes (STL, COLLADA, OBJ); Open3D's qhull makes their
# convex hulls. Both stay inside link_geometry.cpp.
