// rig::parallelRanges on the shared helper threads: every index once, whatever the split; no new
// threads per call (OpenCV keeps per-thread storage of every thread that called it, which made
// rigd grow with each capture); nested and concurrent calls finish; a body's exception reaches
// the caller.
#include <gtest/gtest.h>

#include <malloc.h>
#include <sys/syscall.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <fstream>
#include <iostream>
#include <mutex>
#include <set>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include <opencv2/imgproc.hpp>

#include "pipeline/core/parallel_for.h"

namespace {

// Threads of this process (Linux /proc), or -1 elsewhere.
int osThreads() {
  std::ifstream status("/proc/self/status");
  std::string line;
  while (std::getline(status, line)) {
    if (line.rfind("Threads:", 0) == 0) return std::stoi(line.substr(8));
  }
  return -1;
}

TEST(ParallelRanges, EveryIndexOnceForAnySplit) {
  for (int threads : {1, 2, 3, 8}) {
    for (int chunk : {1, 7, 1000}) {
      std::vector<std::atomic<int>> hits(1001);
      rig::parallelRanges(1001, threads, chunk, [&](int begin, int end) {
        for (int i = begin; i < end; ++i) ++hits[i];
      });
      for (const auto& h : hits) ASSERT_EQ(h.load(), 1) << threads << " threads, chunk " << chunk;
    }
  }
}

TEST(ParallelRanges, ManyCallsStartNoNewThreads) {
  // Kernel thread ids (Linux hands them out in increasing order, so a new thread has a new id):
  // 200 calls must run on the caller and the same few helpers, not on 200 fresh threads.
  std::mutex mutex;
  std::set<long> ids;
  auto body = [&](int, int) {
    std::this_thread::sleep_for(std::chrono::microseconds(200));  // let helpers take chunks
    std::lock_guard<std::mutex> lock(mutex);
    ids.insert(static_cast<long>(::syscall(SYS_gettid)));
  };
  rig::parallelRanges(8, 3, 1, body);  // the pool grows to 2 helpers
  const int before = osThreads();
  const int helpers = rig::detail::helperThreadCount();
  for (int i = 0; i < 200; ++i) rig::parallelRanges(8, 3, 1, body);
  EXPECT_EQ(rig::detail::helperThreadCount(), helpers);
  EXPECT_GE(helpers, 2);
  EXPECT_LE(ids.size(), static_cast<size_t>(rig::detail::helperThreadCount() + 1));
  EXPECT_GE(ids.size(), 2u);  // the helpers did take part
  if (before > 0) {
    EXPECT_EQ(osThreads(), before);
  }
}

// A guard on the heap after many OpenCV calls on the helpers (7 KB measured here). It does not
// tell the old per-call threads apart in this small setting (12 KB with them: rigd's creep showed
// in a whole pipeline run per capture); ManyCallsStartNoNewThreads does.
TEST(ParallelRanges, OpenCvCallsOnTheHelpersDoNotGrowTheHeap) {
  const cv::Mat image(512, 1024, CV_8UC3, cv::Scalar(10, 20, 30));
  auto body = [&](int, int) {
    cv::Mat small, grey;
    cv::resize(image, small, cv::Size(512, 256));
    cv::cvtColor(small, grey, cv::COLOR_RGB2GRAY);
  };
  for (int i = 0; i < 20; ++i) rig::parallelRanges(8, 3, 1, body);  // warm-up
  const size_t before = mallinfo2().uordblks;
  if (before == 0) GTEST_SKIP() << "mallinfo2 reports nothing here (a sanitizer's allocator)";
  for (int i = 0; i < 300; ++i) rig::parallelRanges(8, 3, 1, body);
  const long grown = static_cast<long>(mallinfo2().uordblks) - static_cast<long>(before);
  EXPECT_LT(grown, 16 * 1024) << grown << " bytes still allocated after 300 calls";
  std::cout << "heap growth over 300 calls: " << grown << " bytes\n";
}

TEST(ParallelRanges, NestedAndConcurrentCallsFinish) {
  std::atomic<long> sum{0};
  auto nested = [&] {
    rig::parallelFor(16, 4, 1,
                     [&](int i) { rig::parallelFor(50, 4, 5, [&](int j) { sum += i * 50 + j; }); });
  };
  std::vector<std::thread> callers;
  for (int c = 0; c < 3; ++c) callers.emplace_back(nested);
  for (auto& t : callers) t.join();
  const long n = 16 * 50;
  EXPECT_EQ(sum.load(), 3 * n * (n - 1) / 2);
}

TEST(ParallelRanges, ABodysExceptionReachesTheCaller) {
  std::atomic<int> ran{0};
  EXPECT_THROW(rig::parallelFor(100, 3, 1,
                                [&](int i) {
                                  ++ran;
                                  if (i == 10) throw std::runtime_error("bad pixel");
                                }),
               std::runtime_error);
  EXPECT_LT(ran.load(), 100 + 3);
  // The pool still works afterwards.
  std::atomic<int> after{0};
  rig::parallelFor(10, 3, 1, [&](int) { ++after; });
  EXPECT_EQ(after.load(), 10);
}

}  // namespace
