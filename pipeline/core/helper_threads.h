// Process-wide helper threads for rig::parallelRanges. Why not a thread per call: every thread
// that calls into OpenCV gets per-thread storage that OpenCV keeps after the thread ends, so a
// daemon that started fresh threads for each capture grew by ~3.6 KB a capture (rigd soak,
// heaptrack: cv::TLSDataContainer::getData from cv::resize and cv::cvtColor on those threads).
#pragma once

#include <functional>

namespace rig::detail {

// Runs `work` on the calling thread and on up to `helpers` pool threads at once, and returns
// when every run that started has finished. `work` must take its share of a common job itself
// (claiming chunks) and return when none is left: a helper that only gets to start after the
// caller's run has returned does not run it at all, so nested and concurrent calls never wait
// for a thread that is busy elsewhere. The pool grows to the largest `helpers` asked for (at most
// 64) and its threads live until the process ends. `work` must not throw on a helper (it would
// end the process): rig::parallelRanges catches a body's exception and rethrows it here.
void runWithHelpers(int helpers, const std::function<void()>& work);

// Threads the pool has started so far (tests).
int helperThreadCount();

}  // namespace rig::detail
