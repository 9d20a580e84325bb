binpick_module(core
  SOURCES atomic_file.cpp error.cpp input_file.cpp ply_layout.cpp html_svg.cpp pose.cpp shapes.cpp yaml_reader.cpp
  DEPS Eigen3::Eigen yaml-cpp)
