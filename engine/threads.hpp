#pragma once
// Threads of the force loop (OpenMP, when the build has it; docs/performance.md). A run uses one
// thread unless asked for more (`vanedem run --threads N`): sweeps run many runs at once instead.
#include <utility>
#ifdef _OPENMP
#include <omp.h>
#endif

namespace vanedem {

// The most threads a run may ask for: 1 in a build without OpenMP.
#ifdef _OPENMP
inline constexpr int kMaxThreads = 64;
#else
inline constexpr int kMaxThreads = 1;
#endif

// Runs body(t, team) on every thread t of a team of `threads`. With one thread it is a plain call,
// so that a one-thread run is the sequential code, with nothing of OpenMP in its way. The body
// may hold `#pragma omp barrier` (a no-op outside a parallel region).
template <class Body>
void in_parallel([[maybe_unused]] int threads, Body&& body) {
#ifdef _OPENMP
  if (threads > 1) {
#pragma omp parallel num_threads(threads)
    body(omp_get_thread_num(), omp_get_num_threads());
    return;
  }
#endif
  body(0, 1);
}

// The share [first, second) of [0, n) taken by thread t of a team.
inline std::pair<long, long> share(long n, int t, int team) {
  return {n * t / team, n * (t + 1) / team};
}

}  // namespace vanedem
