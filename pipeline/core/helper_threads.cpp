#include "pipeline/core/helper_threads.h"

#include <algorithm>
#include <condition_variable>
#include <memory>
#include <mutex>

#include "pipeline/core/task_threads.h"

namespace rig::detail {
namespace {

constexpr int kMaxHelpers = 64;

// The threads behind runWithHelpers: each call posts one task per helper it wants.
TaskThreads& pool() {
  static TaskThreads threads;
  return threads;
}

// One call's helpers: they run `work` only while the call is open, and the call waits for those
// that did before it returns (so `work` and what it refers to outlive every run of it).
struct Call {
  std::mutex mutex;
  std::condition_variable idle;
  const std::function<void()>* work = nullptr;
  int running = 0;
  bool closed = false;
};

}  // namespace

void runWithHelpers(int helpers, const std::function<void()>& work) {
  if (helpers <= 0) {
    work();
    return;
  }
  auto call = std::make_shared<Call>();
  call->work = &work;
  const std::function<void()> help = [call] {
    {
      std::lock_guard<std::mutex> lock(call->mutex);
      if (call->closed) return;
      ++call->running;
    }
    (*call->work)();
    {
      std::lock_guard<std::mutex> lock(call->mutex);
      --call->running;
    }
    call->idle.notify_all();
  };
  pool().grow(static_cast<size_t>(std::min(helpers, kMaxHelpers)));
  for (int i = 0; i < helpers; ++i) pool().submit(help);
  auto close = [&] {
    std::unique_lock<std::mutex> lock(call->mutex);
    call->closed = true;
    call->idle.wait(lock, [&] { return call->running == 0; });
  };
  try {
    work();
  } catch (...) {
    close();  // helpers still inside `work` must finish before what it refers to goes away
    throw;
  }
  close();
}

int helperThreadCount() {
  return static_cast<int>(pool().threadCount());
}

}  // namespace rig::detail
