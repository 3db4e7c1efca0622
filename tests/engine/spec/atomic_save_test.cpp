// Saves survive the saving process being killed at random points (kill -9), and a
// save onto a full disk fails with a message and leaves the original intact.
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/mount.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <csignal>
#include <algorithm>
#include <chrono>
#include <cstring>
#include <filesystem>
#include <random>
#include <string>
#include <thread>
#include <vector>

#include "common/atomic_file.hpp"
#include "spec/robot_spec.hpp"

namespace sinew {
namespace {

namespace fs = std::filesystem;

class TempFolder {
 public:
  TempFolder() {
    std::string pattern = (fs::temp_directory_path() / "sinew-save-test-XXXXXX").string();
    if (mkdtemp(pattern.data()) == nullptr) throw std::runtime_error("mkdtemp failed");
    path_ = pattern;
  }
  ~TempFolder() {
    std::error_code ec;
    fs::remove_all(path_, ec);
  }
  std::string file(const std::string& name) const { return (path_ / name).string(); }
  const fs::path& path() const { return path_; }
  int temporaries() const {
    int n = 0;
    for (const auto& e : fs::directory_iterator(path_)) n += e.path().filename().string().find(".tmp-") != std::string::npos;
    return n;
  }

 private:
  fs::path path_;
};

RobotSpec puppy() {
  auto s = load_robot(std::string(SINEW_SOURCE_DIR) + "/robots/puppy.json");
  EXPECT_TRUE(s.ok()) << (s.ok() ? "" : s.error().message);
  return s.ok() ? *s : RobotSpec{};
}

// two versions of a large robot file (the second about 300 KB)
struct Versions {
  RobotSpec a, b;
  std::string text_a, text_b;
};
Versions versions() {
  Versions v;
  v.a = puppy();
  v.b = v.a;
  v.b.description = std::string(256 << 10, 'd');
  v.b.material.youngs_modulus *= 1.5;
  v.text_a = robot_to_json(v.a);
  v.text_b = robot_to_json(v.b);
  return v;
}

TEST(AtomicSave, KilledMidSaveLeavesTheOldOrTheNewFileIntact) {
  const Versions v = versions();
  ASSERT_NE(v.text_a, v.text_b);
  TempFolder dir;
  const std::string path = dir.file("robot.json");
  ASSERT_TRUE(save_robot(path, v.a).ok());

  // kill points spread over about three saves of the larger version, however fast this
  // machine (or sanitizer) saves, counted from when the child has started saving (so that a
  // busy machine's late fork does not push every kill before the first save ends)
  const auto t0 = std::chrono::steady_clock::now();
  for (int i = 0; i < 4; ++i) ASSERT_TRUE(save_robot(path, v.b).ok());
  const int save_us = static_cast<int>(
      std::chrono::duration_cast<std::chrono::microseconds>(std::chrono::steady_clock::now() - t0).count() / 4);
  ASSERT_TRUE(save_robot(path, v.a).ok());
  std::mt19937 rng(20261213);
  std::uniform_int_distribution<int> delay_us(0, std::max(2000, 3 * save_us));
  constexpr int kKills = 200;
  int saw_a = 0, saw_b = 0, max_temporaries = 0;
  for (int kill_no = 0; kill_no < kKills; ++kill_no) {
    int started[2];
    ASSERT_EQ(pipe(started), 0);
    const pid_t child = fork();
    ASSERT_GE(child, 0);
    if (child == 0) {
      // the saving process: says it runs, then alternates versions as fast as it can until it is killed
      close(started[0]);
      const char go = 1;
      (void)!write(started[1], &go, 1);
      for (long i = 0;; ++i) (void)save_robot(path, (i % 2) ? v.a : v.b);
    }
    close(started[1]);
    char go = 0;
    ASSERT_EQ(read(started[0], &go, 1), 1);
    close(started[0]);
    std::this_thread::sleep_for(std::chrono::microseconds(delay_us(rng)));
    ASSERT_EQ(kill(child, SIGKILL), 0);
    int status = 0;
    ASSERT_EQ(waitpid(child, &status, 0), child);
    ASSERT_TRUE(WIFSIGNALED(status) && WTERMSIG(status) == SIGKILL);

    // exactly one of the two versions, byte for byte, and it loads and validates
    auto text = read_file(path);
    ASSERT_TRUE(text.ok()) << "kill " << kill_no << ": " << text.error().message;
    const bool is_a = *text == v.text_a, is_b = *text == v.text_b;
    ASSERT_TRUE(is_a || is_b) << "kill " << kill_no << ": torn file of " << text->size() << " bytes";
    saw_a += is_a;
    saw_b += is_b;
    auto loaded = load_robot(path);
    ASSERT_TRUE(loaded.ok()) << loaded.error().message;
    EXPECT_EQ(robot_to_json(*loaded), is_a ? v.text_a : v.text_b);
    // a killed save may leave its temporary; the next save removes it
    max_temporaries = std::max(max_temporaries, dir.temporaries());
    ASSERT_LE(dir.temporaries(), 1) << "kill " << kill_no << ": temporaries pile up";
  }
  ASSERT_TRUE(save_robot(path, v.a).ok());
  EXPECT_EQ(dir.temporaries(), 0);
  std::printf("%d kills survived (one save takes %d us): %d times the old version, %d times the new, at most %d "
              "stray temporary\n",
              kKills, save_us, saw_a, saw_b, max_temporaries);
  EXPECT_GT(saw_a, 0);
  EXPECT_GT(saw_b, 0);
}

TEST(AtomicSave, FullDiskFailsWithAMessageAndKeepsTheOriginal) {
  const Versions v = versions();
  TempFolder dir;
  const std::string mount_point = dir.file("tiny");
  fs::create_directories(mount_point);
  // a real full disk: a 64 KiB tmpfs (needs root or CAP_SYS_ADMIN)
  const bool mounted = mount("tmpfs", mount_point.c_str(), "tmpfs", MS_NOSUID | MS_NODEV, "size=64k") == 0;
  const std::string reason = std::strerror(errno);
  std::string path;
  if (mounted) {
    path = mount_point + "/robot.json";
    ASSERT_TRUE(save_robot(path, v.a).ok());  // the puppy fits (about 20 KB)
    // fill what is left
    {
      std::string filler(4096, 'f');
      FILE* f = std::fopen((mount_point + "/filler").c_str(), "wb");
      ASSERT_NE(f, nullptr);
      while (std::fwrite(filler.data(), 1, filler.size(), f) == filler.size()) {
      }
      std::fclose(f);
    }
    Status st = save_robot(path, v.b);
    ASSERT_FALSE(st.ok());
    EXPECT_EQ(st.error().code, ErrorCode::kIo);
    EXPECT_NE(st.error().message.find("No space left on device"), std::string::npos) << st.error().message;
    EXPECT_NE(st.error().message.find("the original file is unchanged"), std::string::npos) << st.error().message;
    EXPECT_EQ(*read_file(path), v.text_a);
    int temporaries = 0;
    for (const auto& e : fs::directory_iterator(mount_point))
      temporaries += e.path().filename().string().find(".tmp-") != std::string::npos;
    EXPECT_EQ(temporaries, 0);
    EXPECT_TRUE(load_robot(path).ok());
    std::printf("full 64 KiB tmpfs: %s\n", st.error().message.c_str());
    umount2(mount_point.c_str(), MNT_DETACH);
  } else {
    // no mount permission: a file size limit is the closest real failure (EFBIG)
    std::printf("tmpfs mount not permitted (%s): using RLIMIT_FSIZE instead\n", reason.c_str());
    path = dir.file("robot.json");
    ASSERT_TRUE(save_robot(path, v.a).ok());
    rlimit old_limit{};
    ASSERT_EQ(getrlimit(RLIMIT_FSIZE, &old_limit), 0);
    auto old_handler = std::signal(SIGXFSZ, SIG_IGN);
    rlimit small = old_limit;
    small.rlim_cur = 64 * 1024;
    ASSERT_EQ(setrlimit(RLIMIT_FSIZE, &small), 0);
    Status st = save_robot(path, v.b);
    setrlimit(RLIMIT_FSIZE, &old_limit);
    std::signal(SIGXFSZ, old_handler);
    ASSERT_FALSE(st.ok());
    EXPECT_NE(st.error().message.find("the original file is unchanged"), std::string::npos) << st.error().message;
    EXPECT_EQ(*read_file(path), v.text_a);
    EXPECT_EQ(dir.temporaries(), 0);
  }
}

TEST(AtomicSave, StaleTemporariesOfDeadProcessesAreRemovedOthersKept) {
  TempFolder dir;
  const std::string path = dir.file("r.json");
  // a dead process's temporary, a live process's (ours: pid 1 is always alive), and an unrelated file
  const pid_t dead = [] {
    const pid_t p = fork();
    if (p == 0) _exit(0);
    waitpid(p, nullptr, 0);
    return p;
  }();
  const std::string stale = path + ".tmp-" + std::to_string(dead) + "-abcdef";
  const std::string live = path + ".tmp-1-abcdef";
  const std::string other = dir.file("notes.tmp-1-abcdef");
  for (const auto& f : {stale, live, other}) ASSERT_TRUE(write_file_atomic(f, "x").ok());
  ASSERT_TRUE(write_file_atomic(path, "content").ok());
  EXPECT_FALSE(fs::exists(stale));
  EXPECT_TRUE(fs::exists(live));
  EXPECT_TRUE(fs::exists(other));
}

}  // namespace
}  // namespace sinew
