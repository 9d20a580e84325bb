#include "core/atomic_file.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>

#include "binpick/core/error.h"

namespace binpick {
namespace {

namespace fs = std::filesystem;

// The file the write lands in: `path` itself, or, when `path` is a symlink, the regular
// file it points to (the link stays a link). A directory, FIFO, device node or socket is
// refused: renaming over it would replace what the user pointed at with a plain file.
std::string target_of(const std::string& path) {
  struct stat st {};
  if (::lstat(path.c_str(), &st) != 0) return path;  // a new file
  std::string target = path;
  if (S_ISLNK(st.st_mode)) {
    std::error_code ec;
    const fs::path resolved = fs::canonical(path, ec);
    if (ec) {
      if (ec == std::errc::too_many_symbolic_link_levels) throw InputError(path, "", "cannot write: symlink loop");
      // A dangling link: write where it points, as a new file.
      const fs::path to = fs::read_symlink(path, ec);
      if (ec) throw InputError(path, "", "cannot write: " + ec.message());
      return (to.is_absolute() ? to : fs::path(path).parent_path() / to).string();
    }
    target = resolved.string();
    if (::stat(target.c_str(), &st) != 0) return target;
  }
  if (!S_ISREG(st.st_mode)) {
    const char* kind = S_ISDIR(st.st_mode) ? "a directory" : S_ISFIFO(st.st_mode) ? "a FIFO"
                       : (S_ISCHR(st.st_mode) || S_ISBLK(st.st_mode)) ? "a device node" : "not a regular file";
    throw InputError(path, "", std::string("cannot write: the path is ") + kind + ", expected a regular file or a new name");
  }
  return target;
}

// After the rename, the directory entry itself must reach the disk for the new file to
// survive a power cut.
void sync_directory(const std::string& file) {
  std::string dir = fs::path(file).parent_path().string();
  if (dir.empty()) dir = ".";
  const int fd = ::open(dir.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (fd < 0) return;
  ::fsync(fd);
  ::close(fd);
}

}  // namespace

void write_file_atomically(const std::string& path, const std::string& contents) {
  const std::string target = target_of(path);
  const std::string tmp = target + ".tmp." + std::to_string(::getpid());
  const int fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC | O_NOFOLLOW, 0644);
  if (fd < 0) throw InputError(path, "", std::string("cannot write: ") + std::strerror(errno));
  size_t done = 0;
  while (done < contents.size()) {
    const ssize_t n = ::write(fd, contents.data() + done, contents.size() - done);
    if (n < 0) {
      if (errno == EINTR) continue;
      const int err = errno;
      ::close(fd);
      ::unlink(tmp.c_str());
      throw InputError(path, "", std::string("cannot write: ") + std::strerror(err));
    }
    done += static_cast<size_t>(n);
  }
  if (::fsync(fd) != 0) {
    const int err = errno;
    ::close(fd);
    ::unlink(tmp.c_str());
    throw InputError(path, "", std::string("cannot write: ") + std::strerror(err));
  }
  if (::close(fd) != 0) {
    const int err = errno;
    ::unlink(tmp.c_str());
    throw InputError(path, "", std::string("cannot write: ") + std::strerror(err));
  }
  if (std::rename(tmp.c_str(), target.c_str()) != 0) {
    const int err = errno;
    ::unlink(tmp.c_str());
    throw InputError(path, "", std::string("cannot replace file: ") + std::strerror(err));
  }
  sync_directory(target);
}

}  // namespace binpick
