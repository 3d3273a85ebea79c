#pragma once
// A small fixed-size thread pool for deterministic parallel loops: results are written by index,
// so what is computed never depends on which thread ran which index.

#include <condition_variable>
#include <exception>
#include <functional>
#include <mutex>
#include <thread>
#include <vector>

namespace rfekit::optim {

class ThreadPool {
 public:
  // threads >= 1 workers in total: threads - 1 background threads plus the calling thread.
  explicit ThreadPool(int threads);
  ~ThreadPool();
  ThreadPool(const ThreadPool&) = delete;
  ThreadPool& operator=(const ThreadPool&) = delete;

  int threads() const { return threads_; }

  // Runs task(index, worker) for every index in [0, count) and returns when all are done; worker
  // is in [0, threads()) and no two concurrent calls share a worker. If tasks throw, the exception
  // of the lowest index is rethrown after all tasks finished. Not reentrant.
  void ParallelFor(int count, const std::function<void(int index, int worker)>& task);

 private:
  void WorkerLoop(int worker);
  void RunTasks(int worker);

  int threads_;
  std::vector<std::thread> background_;
  std::mutex mutex_;
  std::condition_variable wake_;
  std::condition_variable done_;
  const std::function<void(int, int)>* task_ = nullptr;
  int count_ = 0;
  int next_ = 0;          // next index to hand out (guarded by mutex_)
  int busy_ = 0;          // background threads still working on the current generation
  long generation_ = 0;   // incremented per ParallelFor
  bool stop_ = false;
  int error_index_ = -1;  // lowest index that threw
  std::exception_ptr error_;
};

}  // namespace rfekit::optim
