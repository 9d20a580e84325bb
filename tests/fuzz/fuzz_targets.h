// One entry point per parser that takes outside data. libFuzzer calls it with mutated
// bytes (fuzz_main.cpp, built by ./x fuzz with clang); the test suite replays the seed
// corpus and every input that once crashed through the same function
// (replay_test.cpp), so ./x test keeps every finding fixed without clang.
//
// An entry point writes the bytes where the reader expects a file (next to the shipped
// files it refers to) and reads it. A clean InputError is the expected answer to bad
// bytes; anything else escapes: another exception (exit 3 at the CLI), a crash, a hang.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

namespace binpick::fuzz {

// True when the bytes were read, false when refused with an InputError.
using Target = bool (*)(const std::string& bytes);

struct NamedTarget {
  const char* name;  // also the corpus folder: tests/fuzz/corpus/<name>/
  Target run;
};

const std::vector<NamedTarget>& targets();
// nullptr when there is no such target.
Target find_target(const std::string& name);

}  // namespace binpick::fuzz
