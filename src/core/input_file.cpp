#include "core/input_file.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cctype>
#include <cerrno>
#include <cstring>
#include <filesystem>

#include "binpick/core/error.h"

namespace binpick {
namespace {

std::string open_error(int err) {
  switch (err) {
    case ENOENT: return "no such file";
    case ENOTDIR: return "no such file (a part of the path is not a directory)";
    case ELOOP: return "symlink loop (too many levels of symbolic links)";
    case EACCES: return "permission denied";
    default: return std::string("cannot open: ") + std::strerror(err);
  }
}

const char* kind_of(mode_t mode) {
  if (S_ISDIR(mode)) return "a directory";
  if (S_ISFIFO(mode)) return "a FIFO";
  if (S_ISCHR(mode)) return "a character device";
  if (S_ISBLK(mode)) return "a block device";
  if (S_ISSOCK(mode)) return "a socket";
  return "not a regular file";
}

// Opens without blocking (a FIFO's open would wait for a writer) and checks the kind
// and size on the descriptor itself, so that what is checked is what is read.
int open_checked(const std::string& path, std::uint64_t max_bytes, std::uint64_t* size) {
  const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC | O_NONBLOCK | O_NOCTTY);
  if (fd < 0) throw InputError(path, "", open_error(errno));
  struct stat st {};
  if (::fstat(fd, &st) != 0) {
    const int err = errno;
    ::close(fd);
    throw InputError(path, "", std::string("cannot stat: ") + std::strerror(err));
  }
  if (!S_ISREG(st.st_mode)) {
    ::close(fd);
    throw InputError(path, "", std::string("is ") + kind_of(st.st_mode) + ", expected a regular file");
  }
  *size = static_cast<std::uint64_t>(st.st_size);
  if (*size > max_bytes) {
    ::close(fd);
    throw InputError(path, "", "file is " + std::to_string(*size) + " bytes, more than the " +
                                   std::to_string(max_bytes) + " bytes any input of this kind may have");
  }
  return fd;
}

}  // namespace

std::uint64_t check_input_file(const std::string& path, std::uint64_t max_bytes) {
  std::uint64_t size = 0;
  ::close(open_checked(path, max_bytes, &size));
  return size;
}

std::string read_input_file(const std::string& path, std::uint64_t max_bytes) {
  std::uint64_t size = 0;
  const int fd = open_checked(path, max_bytes, &size);
  std::string text(static_cast<size_t>(size), '\0');
  size_t done = 0;
  while (done < text.size()) {
    const ssize_t n = ::read(fd, &text[done], text.size() - done);
    if (n < 0 && errno == EINTR) continue;
    if (n < 0) {
      const int err = errno;
      ::close(fd);
      throw InputError(path, "", std::string("cannot read: ") + std::strerror(err));
    }
    if (n == 0) break;
    done += static_cast<size_t>(n);
  }
  ::close(fd);
  if (done != text.size()) {
    throw InputError(path, "", "read " + std::to_string(done) + " of " + std::to_string(size) +
                                   " bytes (the file changed while it was read)");
  }
  return text;
}

std::string lower_extension(const std::string& path) {
  std::string ext = std::filesystem::path(path).extension().string();
  for (char& c : ext) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return ext;
}

bool HeaderLines::next(std::string* line) {
  if (pos_ >= bytes_->size()) return false;
  std::size_t eol = bytes_->find('\n', pos_);
  if (eol == std::string::npos) eol = bytes_->size();
  line->assign(*bytes_, pos_, eol - pos_);
  if (!line->empty() && line->back() == '\r') line->pop_back();
  pos_ = eol + 1;
  ++number_;
  return true;
}

}  // namespace binpick
