// Writes a variant of a bundled cell file (one text substitution) into a temporary
// directory next to copies of the files it references, for bad-input tests.
#pragma once

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include "support/scratch.h"

namespace binpick::testing {

inline std::string read_text(const std::string& path) {
  std::ifstream in(path);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

inline std::string robots_dir() { return std::string(BINPICK_SOURCE_DIR) + "/robots"; }

// Returns the path of the variant; fails the test when `from` is not in the file.
inline std::string cell_variant(const std::string& cell_name, const std::string& from, const std::string& to,
                                const std::string& tag) {
  namespace fs = std::filesystem;
  const fs::path dir = testing::scratch_dir("cell_" + tag);
  for (const auto& e : fs::directory_iterator(robots_dir())) fs::copy_file(e.path(), dir / e.path().filename());
  std::string text = read_text(robots_dir() + "/" + cell_name);
  const size_t at = text.find(from);
  EXPECT_NE(at, std::string::npos) << "'" << from << "' not in " << cell_name;
  if (at != std::string::npos) text.replace(at, from.size(), to);
  const fs::path out = dir / cell_name;
  std::ofstream(out) << text;
  return out.string();
}

}  // namespace binpick::testing
