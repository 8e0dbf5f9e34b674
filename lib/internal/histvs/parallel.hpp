#pragma once

namespace histvs {

namespace detail {
// A reference to a callable taking an int, which a std::function would copy
// to the heap: a frame's threaded phases allocate nothing.
struct IndexBody {
  const void* body;
  void (*call)(const void* body, int i);
  void operator()(int i) const { call(body, i); }
};
void parallelFor(int threads, int count, IndexBody body);
}  // namespace detail

// Runs body(i) for every i in [0, count) on `threads` threads of one
// process-wide pool per thread count, made on first use and kept (the
// calling thread is one of them; threads = 1 runs the calls in order on the
// calling thread). Every threaded phase of histvs (the histogram pass, the
// photometric pass, the simulator's renderers) runs here, so that a frame's
// phases hand work to the same worker instead of one pool's worker to
// another's (docs/cost-model.md, the closed loop: 197 -> 151 us a frame on
// two cores). Which thread runs which i is not fixed: a body must write
// only what belongs to its i. Throws InvalidArgument (histvs/error.hpp) for
// threads outside 1..256 or a negative count; what a body throws reaches
// the caller.
template <class Body>
void parallelFor(int threads, int count, const Body& body) {
  detail::parallelFor(threads, count, {&body, [](const void* b, int i) { (*static_cast<const Body*>(b))(i); }});
}

}  // namespace histvs
