// The process-wide pool of histvs/parallel.hpp: every index once, on as many
// threads as asked and no more, for callers on several threads at once,
// errors named, a body's exception passed on.
#include "histvs/parallel.hpp"

#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <mutex>
#include <set>
#include <stdexcept>
#include <thread>
#include <vector>

#include "histvs/error.hpp"

namespace histvs {
namespace {

TEST(Parallel, RunsEveryIndexExactlyOnce) {
  for (int threads : {1, 2, 3})
    for (int count : {0, 1, 2, 7, 1000}) {
      std::vector<std::atomic<int>> hits(static_cast<std::size_t>(count));
      parallelFor(threads, count, [&](int i) { hits[static_cast<std::size_t>(i)]++; });
      for (int i = 0; i < count; ++i) EXPECT_EQ(hits[static_cast<std::size_t>(i)], 1) << threads << " " << i;
    }
}

TEST(Parallel, UsesNoMoreThreadsThanAskedAndTheCallerIsOne) {
  // Bodies that wait long enough for every free worker to join show how
  // many threads the pool lets in.
  for (int threads : {1, 2}) {
    std::mutex lock;
    std::set<std::thread::id> seen;
    parallelFor(threads, 16, [&](int) {
      std::this_thread::sleep_for(std::chrono::milliseconds(2));
      std::lock_guard guard(lock);
      seen.insert(std::this_thread::get_id());
    });
    EXPECT_LE(static_cast<int>(seen.size()), threads);
    if (threads == 1) {
      EXPECT_EQ(seen.count(std::this_thread::get_id()), 1U);
    }
  }
}

TEST(Parallel, CallersOnSeveralThreadsShareThePool) {
  // Objects used from different threads (docs/python.md, "The GIL") meet in
  // the same pool: each caller still gets every one of its indices once.
  constexpr int kCallers = 3, kRounds = 200, kCount = 64;
  std::vector<std::vector<int>> sums(kCallers, std::vector<int>(kCount, 0));
  std::vector<std::thread> callers;
  for (int c = 0; c < kCallers; ++c)
    callers.emplace_back([&, c] {
      for (int round = 0; round < kRounds; ++round)
        parallelFor(2, kCount, [&](int i) { ++sums[static_cast<std::size_t>(c)][static_cast<std::size_t>(i)]; });
    });
  for (std::thread& t : callers) t.join();
  for (int c = 0; c < kCallers; ++c)
    for (int i = 0; i < kCount; ++i)
      EXPECT_EQ(sums[static_cast<std::size_t>(c)][static_cast<std::size_t>(i)], kRounds) << c << " " << i;
}

TEST(Parallel, NamesABadThreadCountOrCount) {
  const auto nothing = [](int) {};
  EXPECT_THROW(parallelFor(0, 4, nothing), InvalidArgument);
  EXPECT_THROW(parallelFor(257, 4, nothing), InvalidArgument);
  EXPECT_THROW(parallelFor(2, -1, nothing), InvalidArgument);
  try {
    parallelFor(0, 4, nothing);
  } catch (const InvalidArgument& e) {
    EXPECT_NE(std::string(e.what()).find("got 0"), std::string::npos) << e.what();
  }
}

TEST(Parallel, PassesABodysExceptionToTheCaller) {
  for (int threads : {1, 2})
    EXPECT_THROW(parallelFor(threads, 8,
                             [](int i) {
                               if (i == 5) throw std::runtime_error("body 5");
                             }),
                 std::runtime_error);
}

}  // namespace
}  // namespace histvs
