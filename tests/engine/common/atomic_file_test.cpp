#include "common/atomic_file.hpp"

#include <gtest/gtest.h>
#include <sys/resource.h>
#include <sys/stat.h>
#include <unistd.h>

#include <csignal>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

namespace sinew {
namespace {

namespace fs = std::filesystem;

class AtomicFile : public ::testing::Test {
 protected:
  void SetUp() override {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    dir_ = fs::temp_directory_path() / ("sinew_atomic_" + std::string(info->name()) + "_" + std::to_string(::getpid()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override {
    std::error_code ec;
    fs::permissions(dir_, fs::perms::owner_all, ec);
    fs::remove_all(dir_, ec);
  }
  std::string file(const std::string& name) const { return (dir_ / name).string(); }
  std::vector<std::string> entries() const {
    std::vector<std::string> names;
    for (const auto& e : fs::directory_iterator(dir_)) names.push_back(e.path().filename().string());
    return names;
  }
  fs::path dir_;
};

TEST_F(AtomicFile, WritesAndReadsBack) {
  const std::string content = std::string("binary\0data\nline\r\n", 18) + std::string(100000, 'x');
  Status st = write_file_atomic(file("a.txt"), content);
  ASSERT_TRUE(st.ok()) << st.error().message;
  Result<std::string> back = read_file(file("a.txt"));
  ASSERT_TRUE(back.ok()) << back.error().message;
  EXPECT_EQ(*back, content);
  EXPECT_EQ(entries(), std::vector<std::string>{"a.txt"});  // no temporary left behind
  // readable by others like a normally created file
  struct stat sb {};
  ASSERT_EQ(::stat(file("a.txt").c_str(), &sb), 0);
  EXPECT_EQ(sb.st_mode & 0777, 0644u);
}

TEST_F(AtomicFile, WritesEmptyContent) {
  ASSERT_TRUE(write_file_atomic(file("empty"), "").ok());
  Result<std::string> back = read_file(file("empty"));
  ASSERT_TRUE(back.ok());
  EXPECT_EQ(*back, "");
}

TEST_F(AtomicFile, Overwrites) {
  ASSERT_TRUE(write_file_atomic(file("a.txt"), "a much longer first version of the file").ok());
  ASSERT_TRUE(write_file_atomic(file("a.txt"), "short").ok());
  EXPECT_EQ(*read_file(file("a.txt")), "short");
  EXPECT_EQ(entries(), std::vector<std::string>{"a.txt"});
}

TEST_F(AtomicFile, MissingFolderFailsWithoutLeftovers) {
  Status st = write_file_atomic(file("missing/a.txt"), "content");
  ASSERT_FALSE(st.ok());
  EXPECT_EQ(st.error().code, ErrorCode::kIo);
  EXPECT_NE(st.error().message.find("missing/a.txt"), std::string::npos) << st.error().message;
  EXPECT_TRUE(entries().empty());
}

TEST_F(AtomicFile, FailedWriteKeepsOriginalAndLeavesNoTemporary) {
  ASSERT_TRUE(write_file_atomic(file("a.txt"), "original").ok());
  // a file size limit makes write() fail with EFBIG part way, even for root
  rlimit old_limit{};
  ASSERT_EQ(::getrlimit(RLIMIT_FSIZE, &old_limit), 0);
  auto old_handler = std::signal(SIGXFSZ, SIG_IGN);
  rlimit small = old_limit;
  small.rlim_cur = 16;
  ASSERT_EQ(::setrlimit(RLIMIT_FSIZE, &small), 0);
  Status st = write_file_atomic(file("a.txt"), std::string(4096, 'n'));
  ::setrlimit(RLIMIT_FSIZE, &old_limit);
  std::signal(SIGXFSZ, old_handler);

  ASSERT_FALSE(st.ok());
  EXPECT_EQ(st.error().code, ErrorCode::kIo);
  EXPECT_NE(st.error().message.find("original file is unchanged"), std::string::npos) << st.error().message;
  EXPECT_EQ(*read_file(file("a.txt")), "original");
  EXPECT_EQ(entries(), std::vector<std::string>{"a.txt"});
}

TEST_F(AtomicFile, TargetIsAFolderFailsAndCleansUp) {
  fs::create_directories(dir_ / "sub");
  Status st = write_file_atomic(file("sub"), "content");
  ASSERT_FALSE(st.ok());
  EXPECT_EQ(st.error().code, ErrorCode::kIo);
  EXPECT_TRUE(fs::is_directory(dir_ / "sub"));
  EXPECT_EQ(entries(), std::vector<std::string>{"sub"});
}

TEST_F(AtomicFile, ReadOnlyFolderKeepsOriginal) {
  if (::geteuid() == 0) GTEST_SKIP() << "root ignores folder permissions";
  ASSERT_TRUE(write_file_atomic(file("a.txt"), "original").ok());
  fs::permissions(dir_, fs::perms::owner_read | fs::perms::owner_exec);
  Status st = write_file_atomic(file("a.txt"), "new");
  fs::permissions(dir_, fs::perms::owner_all);
  ASSERT_FALSE(st.ok());
  EXPECT_EQ(*read_file(file("a.txt")), "original");
  EXPECT_EQ(entries(), std::vector<std::string>{"a.txt"});
}

TEST_F(AtomicFile, ReadErrors) {
  Result<std::string> r = read_file(file("nope"));
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.error().code, ErrorCode::kIo);
  EXPECT_NE(r.error().message.find("nope"), std::string::npos);

  r = read_file(dir_.string());  // a folder is not a readable file
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.error().code, ErrorCode::kIo);
}

}  // namespace
}  // namespace sinew
