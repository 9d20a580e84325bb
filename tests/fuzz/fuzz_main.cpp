// The libFuzzer driver, built by ./x fuzz with clang-14 and
// -fsanitize=fuzzer,address,undefined. One program serves every target; the target is
// named by the environment, as ./x fuzz sets it:
//   BINPICK_FUZZ_TARGET=pcd build-fuzz/tests/fuzz/binpick_fuzz -max_total_time=60 CORPUS
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>

#include "fuzz_targets.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const binpick::fuzz::Target target = [] {
    const char* name = std::getenv("BINPICK_FUZZ_TARGET");
    const binpick::fuzz::Target t = binpick::fuzz::find_target(name ? name : "");
    if (t == nullptr) {
      std::fprintf(stderr, "binpick_fuzz: set BINPICK_FUZZ_TARGET to a target name (got '%s')\n", name ? name : "");
      std::abort();
    }
    return t;
  }();
  (void)target(std::string(reinterpret_cast<const char*>(data), size));
  return 0;
}
