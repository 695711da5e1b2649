// Worker threads woken per parallelFor call; ranges handed out through an atomic counter.
#include "pipeline/rnnet/thread_pool.h"

#include <algorithm>

namespace rig::rnnet {

struct ThreadPool::Job {
  const std::function<void(int, int)>* body = nullptr;
  int count = 0, chunks = 0;
  std::atomic<int> next{0}, done{0};
  std::mutex mutex;
  std::condition_variable finished;
  std::exception_ptr error;
};

ThreadPool::ThreadPool(int threads) : threads_(std::max(1, threads)) {
  for (int i = 1; i < threads_; ++i) workers_.emplace_back([this] { workerLoop(); });
}

ThreadPool::~ThreadPool() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    stop_ = true;
  }
  wake_.notify_all();
  for (std::thread& t : workers_) t.join();
}

void ThreadPool::work(Job& job) {
  for (;;) {
    const int chunk = job.next.fetch_add(1);
    if (chunk >= job.chunks) return;
    const int begin = static_cast<int>(static_cast<long>(job.count) * chunk / job.chunks);
    const int end = static_cast<int>(static_cast<long>(job.count) * (chunk + 1) / job.chunks);
    try {
      (*job.body)(begin, end);
    } catch (...) {
      std::lock_guard<std::mutex> lock(job.mutex);
      if (!job.error) job.error = std::current_exception();
    }
    if (job.done.fetch_add(1) + 1 == job.chunks) {
      std::lock_guard<std::mutex> lock(job.mutex);
      job.finished.notify_all();
    }
  }
}

void ThreadPool::workerLoop() {
  long seen = 0;
  for (;;) {
    std::shared_ptr<Job> job;
    {
      std::unique_lock<std::mutex> lock(mutex_);
      wake_.wait(lock, [&] { return stop_ || generation_ != seen; });
      if (stop_) return;
      seen = generation_;
      job = job_;  // keeps the job alive even if the caller has already moved on
    }
    if (job) work(*job);
  }
}

void ThreadPool::parallelFor(int count, const std::function<void(int, int)>& body,
                             double workPerItem) {
  if (count <= 0) return;
  constexpr double kMinWorkPerChunk = 50000;  // ~10-50 us: above the cost of a wake-up
  const double chunksWorthIt = count * workPerItem / kMinWorkPerChunk;
  const int chunks = static_cast<int>(
      std::min<double>({static_cast<double>(count), 4.0 * threads_, chunksWorthIt}));
  if (threads_ == 1 || chunks <= 1) {
    body(0, count);
    return;
  }
  auto job = std::make_shared<Job>();
  job->body = &body;
  job->count = count;
  job->chunks = chunks;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    job_ = job;
    ++generation_;
  }
  wake_.notify_all();
  work(*job);
  {
    std::unique_lock<std::mutex> lock(job->mutex);
    job->finished.wait(lock, [&] { return job->done.load() == job->chunks; });
  }
  {
    std::lock_guard<std::mutex> lock(mutex_);
    if (job_ == job) job_.reset();
  }
  if (job->error) std::rethrow_exception(job->error);
}

}  // namespace rig::rnnet
