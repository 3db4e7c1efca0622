#include "common/atomic_file.hpp"

#include <dirent.h>
#include <fcntl.h>
#include <signal.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>

namespace sinew {
namespace {

std::string folder_of(const std::string& path) {
  const std::string dir = std::filesystem::path(path).parent_path().string();
  return dir.empty() ? "." : dir;
}

// removes temporaries of `path` left by saves that were killed: their names carry the
// saving process's id ("<name>.tmp-<pid>-XXXXXX"), and only those of dead processes go
void remove_stale_temporaries(const std::string& path) {
  const std::string prefix = std::filesystem::path(path).filename().string() + ".tmp-";
  const std::string dir = folder_of(path);
  DIR* d = opendir(dir.c_str());
  if (d == nullptr) return;
  while (const dirent* e = readdir(d)) {
    const std::string name = e->d_name;
    if (name.compare(0, prefix.size(), prefix) != 0) continue;
    const std::string rest = name.substr(prefix.size());
    const size_t dash = rest.find('-');
    if (dash == std::string::npos || dash == 0 || rest.size() != dash + 7) continue;
    const std::string pid_text = rest.substr(0, dash);
    if (pid_text.find_first_not_of("0123456789") != std::string::npos || pid_text.size() > 9) continue;
    const pid_t pid = static_cast<pid_t>(std::stol(pid_text));
    if (pid == getpid() || kill(pid, 0) == 0 || errno != ESRCH) continue;  // alive (or not ours to judge)
    unlink((dir + "/" + name).c_str());
  }
  closedir(d);
}

}  // namespace

Status write_file_atomic(const std::string& path, std::string_view content) {
  remove_stale_temporaries(path);
  // temporary in the same directory so rename() stays on one file system
  std::string tmp = path + ".tmp-" + std::to_string(getpid()) + "-XXXXXX";
  int fd = mkostemp(tmp.data(), O_CLOEXEC);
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
  // flush the folder too, so the rename itself survives a power cut
  const int dir_fd = open(folder_of(path).c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (dir_fd >= 0) {
    const int synced = fsync(dir_fd);
    const int err = errno;
    close(dir_fd);
    if (synced != 0 && err == EIO) {
      return Error::io("saving '" + path + "': the new file is in place but flushing its folder failed: " +
                       std::strerror(err) + "; check the disk");
    }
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
