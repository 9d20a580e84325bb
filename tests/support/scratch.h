// A fresh scratch directory for the running test.
//
// ctest runs the tests of one program in parallel, each test in a process of its own, and
// a clean clone's CI may share the machine's temp dir with other runs. A directory named
// only after a tag is shared by every test that uses the tag: one test's remove_all then
// deletes the file another is reading. This name holds the process id and the test, so no
// two running tests share it. The process removes its folder when it exits (a forked
// child does not); set BINPICK_KEEP_SCRATCH=1 to keep it for a look after a failure.
#pragma once

#include <gtest/gtest.h>

#include <filesystem>
#include <string>

#include "support/scratch_root.h"  // process_scratch_root(), unique_scratch_dir()

namespace binpick::testing {

// <temp>/binpick_<pid>/<Suite>.<Test>[/<tag>], emptied and created.
inline std::filesystem::path scratch_dir(const std::string& tag = "") {
  const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
  std::filesystem::path dir = process_scratch_root();
  dir /= info ? std::string(info->test_suite_name()) + "." + info->name() : std::string("no_test");
  if (!tag.empty()) dir /= tag;
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir;
}

}  // namespace binpick::testing
