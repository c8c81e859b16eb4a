// armcal/core/parallel.hpp — run independent work items on several threads.
//
// The CLI keeps OpenCV single-threaded (cv::setNumThreads(0)), so armcal parallelises its own
// loops with std::thread: items are handed out one at a time from a shared counter (dynamic
// scheduling), which balances uneven items such as images of different difficulty.
//
//   std::vector<double> out(n);
//   armcal::parallelFor(n, [&](std::size_t i) { out[i] = expensive(i); });
//
// The first exception thrown by any item is rethrown in the caller after every thread has stopped;
// items not yet started when it was thrown are skipped.
#pragma once

#include <cstddef>
#include <functional>

namespace armcal {

/// Number of worker threads parallelFor uses for `threads` = 0: std::thread::hardware_concurrency()
/// (at least 1), or $ARMCAL_THREADS when set to a positive integer.
int defaultThreadCount();

/// Calls `body(i)` for every i in [0, count) on up to `threads` threads (0 = defaultThreadCount()).
/// `body` must be safe to call concurrently for different i. Runs inline when count ≤ 1 or threads = 1.
void parallelFor(std::size_t count, const std::function<void(std::size_t i)>& body, int threads = 0);

}  // namespace armcal
