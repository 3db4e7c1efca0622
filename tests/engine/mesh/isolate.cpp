// The TetGen guard: every way the child can fail comes back as a typed error, the
// test process survives, and meshing a valid surface still works afterwards.
#include "mesh/isolate.hpp"

#include <gtest/gtest.h>
#include <signal.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <csignal>
#include <cstdlib>
#include <thread>

#include "mesh/tetrahedralize_detail.hpp"
#include "test_meshes.hpp"
#include "../test_speed.hpp"

namespace sinew {
namespace {

bool contains(const std::string& s, const std::string& part) { return s.find(part) != std::string::npos; }

// a valid surface meshes (in a child) after whatever the previous child did
void expect_meshing_still_works() {
  auto good = tetrahedralize(test::icosphere(1));
  ASSERT_TRUE(good.ok()) << good.error().message;
  EXPECT_GT(good->tets.rows(), 10);
  EXPECT_EQ(analyze_tets(*good).inverted_or_flat, 0);
}

Result<TetMesh> with_child(const ChildBody& body, TetrahedralizeOptions options = {}) {
  return detail::tetrahedralize_with_child(test::box_surface(), options, body);
}

TEST(TetgenGuard, SegfaultInTheChildIsAnError) {
  auto m = with_child([](int) { std::raise(SIGSEGV); });
  ASSERT_FALSE(m.ok());
  EXPECT_EQ(m.error().code, ErrorCode::kMeshing);
  // SIGSEGV, or SIGABRT under AddressSanitizer (its handler reports the fault and aborts)
  EXPECT_TRUE(contains(m.error().message, "TetGen crashed (signal 11") ||
              contains(m.error().message, "TetGen crashed (signal 6"))
      << m.error().message;
  expect_meshing_still_works();
}

TEST(TetgenGuard, AbortInTheChildIsAnError) {
  auto m = with_child([](int) { std::abort(); });
  ASSERT_FALSE(m.ok());
  EXPECT_EQ(m.error().code, ErrorCode::kMeshing);
  EXPECT_TRUE(contains(m.error().message, "crashed (signal 6")) << m.error().message;
  expect_meshing_still_works();
}

TEST(TetgenGuard, ExitInTheChildIsAnError) {
  auto m = with_child([](int) { std::exit(3); });
  ASSERT_FALSE(m.ok());
  EXPECT_EQ(m.error().code, ErrorCode::kMeshing);
  EXPECT_TRUE(contains(m.error().message, "exited with status 3")) << m.error().message;
  expect_meshing_still_works();
}

TEST(TetgenGuard, EndlessLoopIsStoppedAtTheTimeLimit) {
  const auto start = std::chrono::steady_clock::now();
  auto m = with_child(
      [](int) {
        volatile unsigned spins = 0;
        for (;;) spins = spins + 1;
      },
      {.time_limit_s = 0.3});
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  ASSERT_FALSE(m.ok());
  EXPECT_EQ(m.error().code, ErrorCode::kMeshing);
  EXPECT_TRUE(contains(m.error().message, "did not finish within the time limit of 0.3 s")) << m.error().message;
  EXPECT_LT(seconds, 2.0 * testing::slowness());
  expect_meshing_still_works();
}

TEST(TetgenGuard, CancelStopsTheChildQuickly) {
  std::atomic<bool> cancel{false};
  std::chrono::steady_clock::time_point asked;
  std::thread canceller([&] {
    std::this_thread::sleep_for(std::chrono::milliseconds(200));
    asked = std::chrono::steady_clock::now();
    cancel = true;
  });
  TetrahedralizeOptions options;
  options.cancel = &cancel;
  auto m = with_child([](int) { pause(); }, options);
  const double latency = std::chrono::duration<double>(std::chrono::steady_clock::now() - asked).count();
  canceller.join();
  ASSERT_FALSE(m.ok());
  EXPECT_EQ(m.error().code, ErrorCode::kCancelled);
  EXPECT_TRUE(contains(m.error().message, "cancelled")) << m.error().message;
  EXPECT_LT(latency, 0.2);
  expect_meshing_still_works();
}

TEST(TetgenGuard, GarbageReplyIsAnError) {
  auto m = with_child([](int fd) { (void)!write(fd, "hello, not a reply", 18); });
  ASSERT_FALSE(m.ok());
  EXPECT_EQ(m.error().code, ErrorCode::kMeshing);
  EXPECT_TRUE(contains(m.error().message, "malformed reply")) << m.error().message;
  expect_meshing_still_works();
}

TEST(TetgenGuard, ShortReplyIsAnError) {
  // a valid frame cut off in the middle of the payload
  auto m = with_child([](int fd) {
    const std::string payload = detail::encode_tet_reply(test::corner_tet());
    // write a frame to a pipe of our own, then forward only half of it
    int p[2];
    if (pipe(p) != 0) _exit(9);
    write_reply(p[1], payload);
    close(p[1]);
    char buf[4096];
    const ssize_t n = read(p[0], buf, sizeof buf);
    (void)!write(fd, buf, static_cast<size_t>(n / 2));
  });
  ASSERT_FALSE(m.ok());
  EXPECT_TRUE(contains(m.error().message, "malformed reply")) << m.error().message;
  expect_meshing_still_works();
}

TEST(TetgenGuard, WellFramedButInconsistentMeshIsAnError) {
  // counts that do not match the bytes, and indices out of range, both refused
  auto counts = with_child([](int fd) {
    std::string payload = detail::encode_tet_reply(test::corner_tet());
    payload.resize(payload.size() - 4);
    write_reply(fd, payload);
  });
  ASSERT_FALSE(counts.ok());
  EXPECT_TRUE(contains(counts.error().message, "unreadable reply")) << counts.error().message;
  auto indices = with_child([](int fd) {
    TetMesh bad = test::corner_tet();
    bad.tets(0, 3) = 7;
    write_reply(fd, detail::encode_tet_reply(bad));
  });
  ASSERT_FALSE(indices.ok());
  EXPECT_TRUE(contains(indices.error().message, "refers to node 7")) << indices.error().message;
}

TEST(TetgenGuard, TetgenErrorCodeComesBackWithItsMeaning) {
  auto m = with_child([](int fd) { write_reply(fd, detail::encode_tet_error(3, "the surface intersects itself")); });
  ASSERT_FALSE(m.ok());
  EXPECT_EQ(m.error().code, ErrorCode::kMeshing);
  EXPECT_TRUE(contains(m.error().message, "failed: the surface intersects itself")) << m.error().message;
}

TEST(TetgenGuard, ValidReplyFromTheChildIsTheMesh) {
  auto m = with_child([](int fd) { write_reply(fd, detail::encode_tet_reply(test::corner_tet())); });
  ASSERT_TRUE(m.ok()) << m.error().message;
  EXPECT_EQ(m->tets.rows(), 1);
  EXPECT_GT(test::tet_volume(*m, 0), 0.0);
}

TEST(TetgenGuard, InProcessPathStillMeshes) {
  auto m = tetrahedralize(test::icosphere(1), {.isolate = false});
  ASSERT_TRUE(m.ok()) << m.error().message;
  EXPECT_EQ(analyze_tets(*m).inverted_or_flat, 0);
}

TEST(TetgenGuard, RealTetgenErrorsComeThroughTheChild) {
  // overlapping coplanar duplicates pass the pre-checks only if the intersection check is off;
  // here the check refuses the overlapping cubes before TetGen runs, in either mode
  const auto s = test::merged(test::box_surface(), test::box_surface(Eigen::Vector3d::Constant(0.5),
                                                                     Eigen::Vector3d::Constant(1.5)));
  for (bool isolate : {true, false}) {
    auto m = tetrahedralize(s, {.isolate = isolate});
    ASSERT_FALSE(m.ok());
    EXPECT_TRUE(contains(m.error().message, "intersects itself")) << m.error().message;
  }
}

TEST(TetgenGuard, ChildBodyThatThrowsIsAnError) {
  auto r = run_isolated([](int) { throw 42; }, {.what = "the test body"});
  ASSERT_FALSE(r.ok());
  EXPECT_TRUE(contains(r.error().message, "the test body exited with status 125")) << r.error().message;
}

TEST(TetgenGuard, LargeRepliesArriveWhole) {
  // more than a pipe buffer: the parent must read while the child writes
  const std::string big(3 << 20, 'x');
  auto r = run_isolated([&](int fd) { write_reply(fd, big); });
  ASSERT_TRUE(r.ok()) << r.error().message;
  EXPECT_EQ(*r, big);
}

TEST(TetgenGuard, ManyThreadsCanMeshAtOnce) {
  // the editor forks from a process with threads: children from four threads at once
  std::vector<std::thread> threads;
  std::atomic<int> ok{0};
  for (int i = 0; i < 4; ++i)
    threads.emplace_back([&] {
      auto m = tetrahedralize(test::icosphere(1));
      if (m.ok() && analyze_tets(*m).inverted_or_flat == 0) ++ok;
    });
  for (auto& t : threads) t.join();
  EXPECT_EQ(ok.load(), 4);
}

}  // namespace
}  // namespace sinew
