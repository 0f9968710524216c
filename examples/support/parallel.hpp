// parallel.hpp — independent jobs on every core (the blocks of sbp's construction, the rows of
// a sweep).
#pragma once
#include <algorithm>
#include <atomic>
#include <cstddef>
#include <exception>
#include <functional>
#include <thread>
#include <vector>

namespace methods {

// The threads parallel_for runs: one a core (at least one, at most 16).
inline std::size_t worker_threads() { return std::max(1u, std::min(std::thread::hardware_concurrency(), 16u)); }

// Runs job(i) for i in [0, count) on worker_threads() threads; rethrows the first error (in the
// order of the threads) after all threads have stopped. done(k), when given, is called on the
// calling thread only (a progress display need not be thread-safe), after each of its jobs, with
// k the jobs finished by all threads so far.
inline void parallel_for(std::size_t count, const std::function<void(std::size_t)>& job,
                         const std::function<void(std::size_t)>& done = {}) {
  const std::size_t threads = worker_threads();
  std::atomic<std::size_t> next{0}, finished{0};
  std::atomic<bool> failed{false};
  std::vector<std::exception_ptr> errors(threads);
  auto work = [&](std::size_t t) {
    for (std::size_t i; !failed && (i = next++) < count;) {
      try {
        job(i);
      } catch (...) {
        errors[t] = std::current_exception();
        failed = true;
      }
      const std::size_t k = ++finished;
      if (t == 0 && done) done(k);
    }
  };
  std::vector<std::thread> pool;
  for (std::size_t t = 1; t < threads; ++t) pool.emplace_back(work, t);
  work(0);
  for (std::thread& th : pool) th.join();
  for (const std::exception_ptr& e : errors)
    if (e) std::rethrow_exception(e);
}

}  // namespace methods
