// Replays every fuzz target's seed corpus and every input that once crashed or hung
// (tests/fuzz/corpus/<target>/, tests/fuzz/regressions/<target>/) through the entry
// point libFuzzer calls: each must end in an InputError or be read, never anything else.
// Under ./x test --sanitize, ASan and UBSan watch the same runs.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "fuzz_targets.h"

namespace binpick::fuzz {
namespace {

namespace fs = std::filesystem;

std::vector<fs::path> files_in(const fs::path& dir) {
  std::vector<fs::path> out;
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) return out;
  for (const auto& e : fs::directory_iterator(dir)) {
    if (e.is_regular_file()) out.push_back(e.path());
  }
  std::sort(out.begin(), out.end());
  return out;
}

std::string bytes_of(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

class Replay : public ::testing::TestWithParam<NamedTarget> {};

}  // namespace

// Test names and failure messages show the target's name.
void PrintTo(const NamedTarget& t, std::ostream* os) { *os << t.name; }

namespace {

TEST_P(Replay, EverySeedAndRegressionEndsCleanly) {
  const NamedTarget t = GetParam();
  const fs::path root = fs::path(BINPICK_SOURCE_DIR) / "tests/fuzz";
  const std::vector<fs::path> seeds = files_in(root / "corpus" / t.name);
  ASSERT_FALSE(seeds.empty()) << "target " << t.name << " has no seed corpus in tests/fuzz/corpus/" << t.name;
  // The seeds are valid files: each must be read, or a check refuses good input.
  for (const fs::path& p : seeds) {
    SCOPED_TRACE(p.string());
    bool read = false;
    EXPECT_NO_THROW(read = t.run(bytes_of(p)));
    EXPECT_TRUE(read) << "a valid seed was refused";
  }
  for (const fs::path& p : files_in(root / "regressions" / t.name)) {
    SCOPED_TRACE(p.string());
    EXPECT_NO_THROW((void)t.run(bytes_of(p)));
  }
}

INSTANTIATE_TEST_SUITE_P(Fuzz, Replay, ::testing::ValuesIn(targets()),
                         [](const ::testing::TestParamInfo<NamedTarget>& info) { return std::string(info.param.name); });

}  // namespace
}  // namespace binpick::fuzz
