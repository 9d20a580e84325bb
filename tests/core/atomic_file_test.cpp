#include "core/atomic_file.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "binpick/core/error.h"
#include "support/scratch.h"

namespace binpick {
namespace {

TEST(AtomicFile, ReplacesContentsAndLeavesNoTemporary) {
  const auto dir = testing::scratch_dir();
  const auto path = (dir / "f.txt").string();
  write_file_atomically(path, "one");
  write_file_atomically(path, "two");
  std::ifstream in(path);
  std::stringstream ss;
  ss << in.rdbuf();
  EXPECT_EQ(ss.str(), "two");
  int files = 0;
  for ([[maybe_unused]] const auto& e : std::filesystem::directory_iterator(dir)) ++files;
  EXPECT_EQ(files, 1);
  std::filesystem::remove_all(dir);
}

TEST(AtomicFile, UnwritableDirectoryIsAnInputError) {
  EXPECT_THROW(write_file_atomically("/nonexistent/dir/f.txt", "x"), InputError);
}

}  // namespace
}  // namespace binpick
