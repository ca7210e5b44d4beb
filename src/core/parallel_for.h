// fn(i) for every i in [0, n) on a few threads, the calling one among them, each taking the
// next index when it is done with one: for work split into independent pieces (the mask's
// blocks) whose costs differ.
#pragma once

#include <algorithm>
#include <atomic>
#include <cstdint>
#include <exception>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "core/thread_count.h"
#include "cspz/status.h"

namespace cspz::detail {

// Runs fn(i) (returning Status) for every i in [0, n) on threads_to_use(threads) threads, at
// most n. Returns the error of the lowest index whose fn failed (an exception counts as an
// internal error), or ok; every index runs either way. REQUIRES: fn may run concurrently for
// different indices.
template <typename Fn>
Status parallel_for(int64_t n, int threads, Fn&& fn) {
  const auto count = static_cast<int>(std::min<int64_t>(threads_to_use(threads), std::max<int64_t>(n, 1)));
  std::atomic<int64_t> next{0};
  std::mutex mu;
  int64_t failed_at = n;
  Status first;
  auto work = [&] {
    for (int64_t i = next++; i < n; i = next++) {
      Status s;
      try {
        s = fn(i);
      } catch (const std::exception& e) {
        s = Status::internal(std::string("parallel work failed: ") + e.what());
      }
      if (!s.is_ok()) {
        const std::lock_guard<std::mutex> lock(mu);
        if (i < failed_at) {
          failed_at = i;
          first = std::move(s);
        }
      }
    }
  };
  std::vector<std::thread> pool;
  for (int t = 1; t < count; ++t) pool.emplace_back(work);
  work();
  for (std::thread& t : pool) t.join();
  return first;
}

}  // namespace cspz::detail
