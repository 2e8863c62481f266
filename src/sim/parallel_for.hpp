#pragma once

// Private to the rendezvous library: independent work items over a few threads.

#include <algorithm>
#include <atomic>
#include <cstddef>
#include <exception>
#include <system_error>
#include <thread>
#include <vector>

namespace rendezvous::detail {

/// Calls fn(k) for every k in [0, count), on up to `threads` threads (the calling
/// thread is one), each item exactly once, in no particular order; rethrows the first
/// (lowest k) exception once all threads are done. Items must not depend on each other.
template <class Fn>
void parallel_for(std::size_t count, int threads, Fn&& fn) {
  std::atomic<std::size_t> next{0};
  std::vector<std::exception_ptr> errors(count);
  auto worker = [&] {
    for (std::size_t k; (k = next.fetch_add(1)) < count;) {
      try {
        fn(k);
      } catch (...) {
        errors[k] = std::current_exception();
      }
    }
  };
  const int n =
      static_cast<int>(std::min<std::size_t>(static_cast<std::size_t>(std::max(1, threads)), count));
  std::vector<std::thread> pool;
  try {
    for (int t = 1; t < n; ++t) pool.emplace_back(worker);
  } catch (const std::system_error&) {
    // No thread to be had: the calling thread and those started take every item.
  }
  worker();
  for (auto& t : pool) t.join();
  for (const auto& e : errors)
    if (e) std::rethrow_exception(e);
}

}  // namespace rendezvous::detail
