#pragma once
// The project's one thread pool: independent tasks 0..n-1 on a few std::threads.
#include <functional>

namespace soty {

/// Runs task(i) for every i in [0, n) on min(threads, n) std::threads (on the calling thread
/// when that is 1). Indices are taken in increasing order from a shared counter, each exactly
/// once; `task` must be safe to call from several threads at once for different indices and
/// does its own locking for anything it shares. After a task throws no new index starts, and
/// once every thread has stopped the exception of the lowest failing index is rethrown.
/// n >= 0, threads >= 1.
void ParallelFor(int n, int threads, const std::function<void(int index)>& task);

}  // namespace soty
