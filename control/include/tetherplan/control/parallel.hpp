// Runs independent jobs (flights) on the available cores.  Results are stored by index, so the output is
// the same whatever the scheduling.
#pragma once

#include <algorithm>
#include <atomic>
#include <condition_variable>
#include <cstdint>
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

// A team of threads kept for a run of many short parallel loops (Ipopt's evaluations: some fifty
// of a few milliseconds each in one solve), which ParallelFor would pay a thread's creation for
// every time.  The workers sleep between loops; Run() has the calling thread work too and returns
// when every job is done.  Like ParallelFor it does not nest: made inside a worker, it has no
// threads of its own and Run() is a plain loop.  Not for concurrent Run() calls.
class WorkerTeam {
 public:
  explicit WorkerTeam(unsigned threads = 0) {
    if (threads == 0) threads = DefaultThreads();
    if (InParallelWorker()) threads = 1;
    for (unsigned t = 1; t < threads; ++t) workers_.emplace_back([this] { Work(); });
  }
  ~WorkerTeam() {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      stop_ = true;
    }
    wake_.notify_all();
    for (auto& t : workers_) t.join();
  }
  WorkerTeam(const WorkerTeam&) = delete;
  WorkerTeam& operator=(const WorkerTeam&) = delete;

  unsigned threads() const { return static_cast<unsigned>(workers_.size()) + 1; }

  // Calls job(i) for i in [0, n); the first exception a job throws is rethrown here.
  void Run(int n, const std::function<void(int)>& job) {
    const bool was_worker = InParallelWorker();
    InParallelWorker() = true;  // as in ParallelFor's jobs: a pool inside a job runs in its thread
    if (workers_.empty() || n < 2) {
      try {
        for (int i = 0; i < n; ++i) job(i);
      } catch (...) {
        InParallelWorker() = was_worker;
        throw;
      }
      InParallelWorker() = was_worker;
      return;
    }
    {
      std::lock_guard<std::mutex> lock(mutex_);
      job_ = &job;
      n_ = n;
      next_ = 0;
      busy_ = static_cast<int>(workers_.size());
      error_ = nullptr;
      ++generation_;
    }
    wake_.notify_all();
    Drain();
    InParallelWorker() = was_worker;
    std::unique_lock<std::mutex> lock(mutex_);
    finished_.wait(lock, [this] { return busy_ == 0; });
    job_ = nullptr;
    if (error_) std::rethrow_exception(error_);
  }

 private:
  void Drain() {
    for (int i = next_++; i < n_; i = next_++) {
      try {
        (*job_)(i);
      } catch (...) {
        std::lock_guard<std::mutex> lock(mutex_);
        if (!error_) error_ = std::current_exception();
        next_ = n_;
      }
    }
  }
  void Work() {
    InParallelWorker() = true;
    std::uint64_t seen = 0;
    std::unique_lock<std::mutex> lock(mutex_);
    for (;;) {
      wake_.wait(lock, [&] { return stop_ || generation_ != seen; });
      if (stop_) return;
      seen = generation_;
      lock.unlock();
      Drain();
      lock.lock();
      if (--busy_ == 0) finished_.notify_one();
    }
  }

  std::vector<std::thread> workers_;
  std::mutex mutex_;
  std::condition_variable wake_, finished_;
  const std::function<void(int)>* job_ = nullptr;
  int n_ = 0, busy_ = 0;
  std::atomic<int> next_{0};
  std::uint64_t generation_ = 0;
  bool stop_ = false;
  std::exception_ptr error_;
};

}  // namespace tetherplan::control
