// SPDX-License-Identifier: MPL-2.0
#pragma once

/// \file
/// `detail::parallel_for(n, threads, fn)`: runs fn(0..n-1) on a few std::threads with dynamic
/// scheduling (an atomic counter), so uneven items (a big mesh, a long matrix row) balance.
/// The first exception thrown by any item stops further work and is rethrown to the caller.
/// Used by the sequence, similarity-matrix and evaluation code; no thread outlives the call.
/// (In `detail` so that it never competes with another `parallel_for` a user brings in with
/// `using namespace descry`.)

#include <algorithm>
#include <atomic>
#include <cstddef>
#include <exception>
#include <functional>
#include <mutex>
#include <thread>
#include <vector>

namespace descry {

/// Number of worker threads for a request: `requested` if > 0, else the hardware concurrency
/// (at least 1), never more than `items`.
inline unsigned resolve_thread_count(unsigned requested, std::size_t items) {
  unsigned t = requested > 0 ? requested : std::max(1u, std::thread::hardware_concurrency());
  if (items < t) t = static_cast<unsigned>(std::max<std::size_t>(items, 1));
  return t;
}

/// Progress of a long computation: called with (items done, items total). Calls are serialised
/// (never two at once) but may come from any worker thread; keep it cheap.
using ProgressCallback = std::function<void(std::size_t done, std::size_t total)>;

namespace detail {

/// Calls `fn(i)` for every i in [0, n), on `threads` threads (0 = hardware concurrency), the
/// calling thread being one of them. `progress`, if set, is called after each finished item.
/// \throws whatever `fn` throws first (remaining items are skipped, running ones finish).
template <class Fn>
void parallel_for(std::size_t n, unsigned threads, Fn&& fn, const ProgressCallback& progress = {}) {
  if (n == 0) return;
  const unsigned t = resolve_thread_count(threads, n);
  std::atomic<std::size_t> next{0};
  std::atomic<bool> failed{false};
  std::exception_ptr error;
  std::mutex mutex;  // guards `error`, `done` and the progress callback
  std::size_t done = 0;
  auto worker = [&] {
    for (;;) {
      if (failed.load(std::memory_order_relaxed)) return;
      const std::size_t i = next.fetch_add(1, std::memory_order_relaxed);
      if (i >= n) return;
      try {
        fn(i);
      } catch (...) {
        std::lock_guard<std::mutex> lock(mutex);
        if (!error) error = std::current_exception();
        failed = true;
        return;
      }
      if (progress) {
        std::lock_guard<std::mutex> lock(mutex);
        progress(++done, n);
      }
    }
  };
  std::vector<std::thread> pool;
  pool.reserve(t - 1);
  try {
    for (unsigned k = 1; k < t; ++k) pool.emplace_back(worker);
  } catch (...) {
    // Could not start a thread: the threads that did start (and this one) do all the work.
  }
  worker();
  for (auto& th : pool) th.join();
  if (error) std::rethrow_exception(error);
}

}  // namespace detail
}  // namespace descry
