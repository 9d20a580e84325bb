// Shared fixtures of the bench tests: scratch directories and small generated datasets
// (the bundled cells and parts come from the sim tests' fixtures).
#pragma once

#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "binpick/bench/bop_writer.h"
#include "binpick/cell/cell.h"
#include "binpick/objects/object_model.h"
#include "sim/sim_test_util.h"  // platform1(), t_part(), source_path()

namespace binpick::testing {

// A fresh directory per test and process (ctest runs tests in parallel).
inline std::filesystem::path scratch_dir(const std::string& tag) {
  const auto dir = std::filesystem::temp_directory_path() / ("binpick_bench_" + tag + "_" + std::to_string(::getpid()));
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir;
}

inline void write_text(const std::filesystem::path& p, const std::string& text) {
  std::filesystem::create_directories(p.parent_path());
  std::ofstream(p) << text;
}

inline std::string read_text(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}

// A small generated dataset: BOP in `dir`, binpick twin in dir/binpick.
inline BopExportSummary make_small_dataset(const std::filesystem::path& dir, int scans, std::uint64_t seed = 3) {
  BopExportOptions o;
  o.scans.scans = scans;
  o.scans.seed = seed;
  return write_bop_dataset(platform1(), {&t_part()}, dir.string(), o);
}

}  // namespace binpick::testing
