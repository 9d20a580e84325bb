// Shared helpers of the kinematics tests: bundled robot paths and scratch URDF files.
#pragma once

#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "binpick/kinematics/kinematic_chain.h"
#include "support/scratch.h"

namespace binpick::test {

inline std::string source_path(const std::string& rel) { return std::string(BINPICK_SOURCE_DIR) + "/" + rel; }
inline std::string kr5_urdf() { return source_path("robots/kr5_sixx_r650.urdf"); }
inline std::string kr30_urdf() { return source_path("robots/kr30_ha.urdf"); }
inline std::string offset_wrist_urdf() { return source_path("tests/kinematics/data/offset_wrist_6r.urdf"); }
inline std::string kr6_layout_urdf() { return source_path("tests/kinematics/data/kr6_r700_sixx_layout.urdf"); }

inline std::string read_file(const std::string& path) {
  std::ifstream in(path);
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

// Writes `text` to a fresh file in the test's scratch directory and returns its path.
inline std::string write_scratch(const std::string& name, const std::string& text) {
  const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
  const std::filesystem::path dir =
      testing::process_scratch_root() / (std::string(info->test_suite_name()) + "." + info->name());
  std::filesystem::create_directories(dir);
  const std::string path = (dir / name).string();
  std::ofstream(path) << text;
  return path;
}

// Full-precision listing of a configuration, to paste a failing case into a test.
inline std::string format_q(const JointVector& q) {
  std::string s = "[";
  char buf[40];
  for (int i = 0; i < q.size(); ++i) {
    std::snprintf(buf, sizeof buf, "%s%.17g", i ? ", " : "", q[i]);
    s += buf;
  }
  return s + "]";
}

}  // namespace binpick::test
