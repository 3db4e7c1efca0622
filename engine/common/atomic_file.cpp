#include "common/atomic_file.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>

namespace sinew {

Status write_file_atomic(const std::string& path, std::string_view content) {
  // temporary in the same directory so rename() stays on one file system
  std::string tmp = path + ".tmp-XXXXXX";
  int fd = mkstemp(tmp.data());
  if (fd < 0) {
    return Error::io("cannot create a temporary file beside '" + path + "': " + std::strerror(errno) +
                     " (check that the folder exists and is writable)");
  }
  auto fail = [&](const char* what) {
    std::string reason = std::strerror(errno);
    close(fd);
    unlink(tmp.c_str());
    return Error::io(std::string("saving '") + path + "' failed while " + what + ": " + reason +
                     "; the original file is unchanged (free some disk space or choose another folder)");
  };
  // write everything, handling short writes
  const char* p = content.data();
  size_t left = content.size();
  while (left > 0) {
    ssize_t n = write(fd, p, left);
    if (n < 0) {
      if (errno == EINTR) continue;
      return fail("writing");
    }
    p += n;
    left -= static_cast<size_t>(n);
  }
  if (fsync(fd) != 0) return fail("flushing to disk");
  if (fchmod(fd, 0644) != 0) return fail("setting permissions");
  if (close(fd) != 0) {
    std::string reason = std::strerror(errno);
    unlink(tmp.c_str());
    return Error::io("saving '" + path + "' failed while closing: " + reason + "; the original file is unchanged");
  }
  if (rename(tmp.c_str(), path.c_str()) != 0) {
    std::string reason = std::strerror(errno);
    unlink(tmp.c_str());
    return Error::io("saving '" + path + "' failed while replacing the original: " + reason +
                     "; the original file is unchanged");
  }
  return ok_status();
}

Result<std::string> read_file(const std::string& path) {
  // an ifstream opens a directory "successfully" and then reads nothing
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec)) return Error::io("cannot read '" + path + "': it is a folder, not a file");
  std::ifstream in(path, std::ios::binary);
  if (!in) return Error::io("cannot open '" + path + "': " + std::strerror(errno));
  std::ostringstream ss;
  ss << in.rdbuf();
  if (in.bad()) return Error::io("cannot read '" + path + "'");
  return ss.str();
}

}  // namespace sinew
