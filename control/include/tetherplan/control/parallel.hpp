// Runs independent jobs (flights) on the available cores.  Results are stored by index, so the output is
// the same whatever the scheduling.
#pragma once

#include <algorithm>
#include <atomic>
#include <exception>
#include <functional>
#include <mutex>
#include <thread>
#include <vector>

namespace tetherplan::control {

// The thread count `threads = 0` means: by default every core; SetDefaultThreads(n) makes it n for
// the whole process (`bench --threads`, one thread per MPI rank).
inline std::atomic<unsigned>& DefaultThreadsSetting() {
  static std::atomic<unsigned> n{0};
  return n;
}
inline void SetDefaultThreads(unsigned n) { DefaultThreadsSetting() = n; }
inline unsigned DefaultThreads() {
  const unsigned n = DefaultThreadsSetting();
  return n > 0 ? n : std::max(1u, std::thread::hardware_concurrency());
}

// True in a thread that runs ParallelFor's jobs.
inline bool& InParallelWorker() {
  thread_local bool in_worker = false;
  return in_worker;
}

// Calls job(i) for i in [0, n) on up to `threads` threads (0: DefaultThreads()), and
// progress(done, n) after each one from the finishing thread (serialised).  The first exception
// thrown by a job is rethrown after all threads have stopped.
// The pool does not nest: called from inside a job (a campaign's plan, made in parallel with the
// others, flies its own verification batch), it runs in the calling thread, which is one of the
// cores already busy.  The results are the same either way: each job writes its own slot.
inline void ParallelFor(int n, const std::function<void(int)>& job, unsigned threads = 0,
                        const std::function<void(int, int)>& progress = {}) {
  if (threads == 0) threads = DefaultThreads();
  if (InParallelWorker()) threads = 1;
  threads = std::min<unsigned>(threads, static_cast<unsigned>(std::max(n, 1)));
  std::atomic<int> next{0}, done{0};
  std::exception_ptr error;
  std::mutex mutex;
  auto worker = [&] {
    const bool was_worker = InParallelWorker();
    InParallelWorker() = true;
    for (int i = next++; i < n; i = next++) {
      try {
        job(i);
      } catch (...) {
        std::lock_guard<std::mutex> lock(mutex);
        if (!error) error = std::current_exception();
        next = n;
      }
      const int finished = ++done;
      if (progress) {
        std::lock_guard<std::mutex> lock(mutex);
        progress(finished, n);
      }
    }
    InParallelWorker() = was_worker;
  };
  std::vector<std::thread> pool;
  for (unsigned t = 1; t < threads; ++t) pool.emplace_back(worker);
  worker();
  for (auto& t : pool) t.join();
  if (error) std::rethrow_exception(error);
}

}  // namespace tetherplan::control
