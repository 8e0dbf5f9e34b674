#include "histvs/parallel.hpp"

#include <oneapi/tbb/blocked_range.h>
#include <oneapi/tbb/parallel_for.h>
#include <oneapi/tbb/task_arena.h>

#include <map>
#include <memory>
#include <mutex>

#include "histvs/error.hpp"

namespace histvs {

namespace {

tbb::task_arena& arena(int threads) {
  static std::mutex lock;
  static std::map<int, std::unique_ptr<tbb::task_arena>> arenas;
  std::lock_guard guard(lock);
  std::unique_ptr<tbb::task_arena>& a = arenas[threads];
  if (!a) a = std::make_unique<tbb::task_arena>(threads);
  return *a;
}

}  // namespace

namespace detail {

void parallelFor(int threads, int count, IndexBody body) {
  if (threads < 1 || threads > 256) detail::fail("threads must be in 1..256, got ", threads, ".");
  if (count < 0) detail::fail("parallelFor needs a non-negative count, got ", count, ".");
  if (threads == 1 || count <= 1) {
    for (int i = 0; i < count; ++i) body(i);
    return;
  }
  arena(threads).execute([&] {
    tbb::parallel_for(tbb::blocked_range<int>(0, count, 1), [&](const tbb::blocked_range<int>& r) {
      for (int i = r.begin(); i < r.end(); ++i) body(i);
    });
  });
}

}  // namespace detail

}  // namespace histvs
