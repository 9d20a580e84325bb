// Writing a file so that a crash never leaves a half-written one: write a temporary
// file next to it, flush it to disk, then rename it over the target.
#pragma once

#include <string>

namespace binpick {

// When `path` is a symlink the file it points to is replaced (the link stays); a
// directory, FIFO or device node at `path` is refused. The directory is synced after the
// rename. Throws InputError(path, "", reason) when the file cannot be written.
void write_file_atomically(const std::string& path, const std::string& contents);

}  // namespace binpick
