// Runs independent jobs on a few threads, for the harness's seeds and
// dataset scenarios.
#pragma once

#include <algorithm>
#include <atomic>
#include <exception>
#include <functional>
#include <mutex>
#include <thread>
#include <vector>

namespace gauntlet::harness {

// Calls job(i) for i in [0, count) on min(threads, count) threads (the
// calling thread alone when that is 1), each job exactly once unless one
// throws: then no new job starts, and the first exception thrown is
// rethrown here once the running jobs are done.
inline void ParallelFor(int count, int threads, const std::function<void(int)>& job) {
  const int workers = std::clamp(threads, 1, std::max(count, 1));
  std::atomic<int> next{0};
  std::mutex error_mutex;
  std::exception_ptr first_error;
  const auto work = [&] {
    for (int i = next++; i < count; i = next++) {
      try {
        job(i);
      } catch (...) {
        std::lock_guard<std::mutex> lock(error_mutex);
        if (!first_error) first_error = std::current_exception();
        next = count;
      }
    }
  };
  if (workers == 1) {
    work();
  } else {
    std::vector<std::thread> pool;
    for (int t = 0; t < workers; ++t) pool.emplace_back(work);
    for (auto& t : pool) t.join();
  }
  if (first_error) std::rethrow_exception(first_error);
}

}  // namespace gauntlet::harness
