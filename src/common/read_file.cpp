#include "vertebra/common/read_file.h"

#include <cerrno>
#include <cstring>

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

namespace vertebra {
namespace {

const char* KindOf(mode_t m) {
  if (S_ISDIR(m)) return "a directory";
  if (S_ISCHR(m)) return "a character device";
  if (S_ISBLK(m)) return "a block device";
  if (S_ISFIFO(m)) return "a FIFO";
  if (S_ISSOCK(m)) return "a socket";
  return "not a regular file";
}

std::string Mib(std::size_t bytes) {
  if (bytes % (std::size_t{1} << 20) == 0) return std::to_string(bytes >> 20) + " MiB";
  return std::to_string(bytes) + " bytes";
}

}  // namespace

Status ReadRegularFile(const std::string& path, std::size_t max_bytes, const std::string& what,
                       std::string* contents) {
  const std::string name = what + " '" + path + "'";
  if (path.empty()) return InvalidArgument(what + ": empty file name");
  struct stat st {};
  if (::stat(path.c_str(), &st) != 0)
    return NotFound(name + ": cannot be opened (" + std::strerror(errno) + ")");
  if (!S_ISREG(st.st_mode)) return InvalidArgument(name + ": not a regular file (" + KindOf(st.st_mode) + ")");
  if (static_cast<unsigned long long>(st.st_size) > max_bytes)
    return InvalidArgument(name + ": " + std::to_string(st.st_size) + " bytes, larger than the limit of " +
                           Mib(max_bytes));
  // O_NONBLOCK: if the path was swapped for a FIFO after stat, open must not hang.
  const int fd = ::open(path.c_str(), O_RDONLY | O_NONBLOCK | O_CLOEXEC);
  if (fd < 0) return NotFound(name + ": cannot be opened (" + std::strerror(errno) + ")");
  struct stat fst {};
  if (::fstat(fd, &fst) != 0 || !S_ISREG(fst.st_mode)) {
    ::close(fd);
    return InvalidArgument(name + ": not a regular file");
  }
  contents->clear();
  contents->reserve(static_cast<std::size_t>(fst.st_size));
  char buf[65536];
  for (;;) {
    const ssize_t n = ::read(fd, buf, sizeof buf);
    if (n < 0 && errno == EINTR) continue;
    if (n < 0) {
      const int err = errno;
      ::close(fd);
      return InvalidArgument(name + ": read failed (" + std::strerror(err) + ")");
    }
    if (n == 0) break;
    // The file may grow while it is read: never hold more than the limit.
    if (contents->size() + static_cast<std::size_t>(n) > max_bytes) {
      ::close(fd);
      contents->clear();
      return InvalidArgument(name + ": larger than the limit of " + Mib(max_bytes));
    }
    contents->append(buf, static_cast<std::size_t>(n));
  }
  ::close(fd);
  return Status::Ok();
}

}  // namespace vertebra
