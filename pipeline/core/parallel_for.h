// A minimal parallel-for over the process-wide helper threads (helper_threads.h) for image passes
// whose results must not depend on the split.
#pragma once

#include <algorithm>
#include <atomic>
#include <exception>
#include <mutex>

#include "pipeline/core/helper_threads.h"

namespace rig {

// Calls body(begin, end) over chunks of [0, count) on `threads` threads. Every index is computed
// independently of the split, so results do not depend on the thread count.
template <typename Body>
void parallelRanges(int count, int threads, int chunk, const Body& body) {
  chunk = std::max(1, chunk);
  std::atomic<int> next{0};
  std::exception_ptr failure;
  std::mutex failureMutex;
  auto worker = [&] {
    try {
      for (int begin = next.fetch_add(chunk); begin < count; begin = next.fetch_add(chunk)) {
        body(begin, std::min(count, begin + chunk));
      }
    } catch (...) {
      std::lock_guard<std::mutex> lock(failureMutex);
      if (!failure) failure = std::current_exception();
      next = count;
    }
  };
  const int chunks = (count + chunk - 1) / chunk;
  const int helpers = std::max(0, std::min(threads, chunks) - 1);
  detail::runWithHelpers(helpers, worker);
  if (failure) std::rethrow_exception(failure);
}

// Calls body(i) for every i in [0, count), in chunks of `chunk` indices.
template <typename Body>
void parallelFor(int count, int threads, int chunk, const Body& body) {
  parallelRanges(count, threads, chunk, [&](int begin, int end) {
    for (int i = begin; i < end; ++i) body(i);
  });
}

}  // namespace rig
