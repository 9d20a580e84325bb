// The process's scratch folder without GoogleTest (support/scratch.h adds the per-test
// folders): for support code that the benchmarks link too. Everything a test program
// writes to the temp dir goes below process_scratch_root(), so nothing is left behind
// when the program exits.
#pragma once

#include <stdlib.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <stdexcept>
#include <string>
#include <system_error>

namespace binpick::testing {

// <temp>/binpick_<pid>: this process's folder, created on first use and removed at the
// process's exit (a forked child, which inherits it, leaves it alone); set
// BINPICK_KEEP_SCRATCH=1 to keep it for a look after a failure.
inline const std::filesystem::path& process_scratch_root() {
  struct Root {
    pid_t owner = ::getpid();
    std::filesystem::path path = std::filesystem::temp_directory_path() / ("binpick_" + std::to_string(owner));
    Root() { std::filesystem::create_directories(path); }
    ~Root() {
      const char* keep = std::getenv("BINPICK_KEEP_SCRATCH");
      if (::getpid() != owner || (keep && *keep && std::string(keep) != "0")) return;
      std::error_code ec;
      std::filesystem::remove_all(path, ec);
    }
  };
  static const Root root;
  return root.path;
}

// A new folder <root>/<prefix>XXXXXX of a unique name (mkdtemp, mode 0700), for helpers
// that may make several at once; throws std::runtime_error when it cannot be made.
inline std::filesystem::path unique_scratch_dir(const std::string& prefix) {
  std::string tmpl = (process_scratch_root() / (prefix + "XXXXXX")).string();
  if (::mkdtemp(tmpl.data()) == nullptr) throw std::runtime_error("cannot make a scratch folder " + tmpl);
  return tmpl;
}

}  // namespace binpick::testing
