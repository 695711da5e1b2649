// A minimal parallel-for over std::thread for the renderer; results never depend on the split.
#pragma once

#include <algorithm>
#include <atomic>
#include <exception>
#include <mutex>
#include <thread>
#include <vector>

namespace rig::synth {

// Calls body(i) for every i in [0, count) on `threads` threads, handing out chunks of `chunk`
// indices. Each index is computed independently, so output is identical for any thread count.
template <typename Body>
void parallelFor(int count, int threads, int chunk, const Body& body) {
  std::atomic<int> next{0};
  std::exception_ptr failure;
  std::mutex failureMutex;
  auto worker = [&] {
    try {
      for (int begin = next.fetch_add(chunk); begin < count; begin = next.fetch_add(chunk)) {
        const int end = std::min(count, begin + chunk);
        for (int i = begin; i < end; ++i) body(i);
      }
    } catch (...) {
      std::lock_guard<std::mutex> lock(failureMutex);
      if (!failure) failure = std::current_exception();
      next = count;
    }
  };
  const int extra = std::max(0, std::min(threads, count) - 1);
  std::vector<std::thread> pool;
  pool.reserve(extra);
  for (int t = 0; t < extra; ++t) pool.emplace_back(worker);
  worker();
  for (auto& thread : pool) thread.join();
  if (failure) std::rethrow_exception(failure);
}

}  // namespace rig::synth
