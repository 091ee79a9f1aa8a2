#pragma once
// A fixed set of worker threads running submitted jobs in submission order
// (the facade's front-end image stage, odometry.cpp). Long-lived threads, so
// that a stream does not start a thread per frame: a new thread costs its
// start and a fresh malloc arena whose first buffers fault their pages in.

#include <condition_variable>
#include <deque>
#include <functional>
#include <future>
#include <mutex>
#include <thread>
#include <vector>

namespace fcvio::odometry {

class WorkerPool {
 public:
  /// `threads` >= 1.
  explicit WorkerPool(int threads);
  /// Runs the jobs still queued, then joins.
  ~WorkerPool();
  WorkerPool(const WorkerPool&) = delete;
  WorkerPool& operator=(const WorkerPool&) = delete;

  /// Queues `job`; its result or exception comes through the future.
  template <class R>
  std::future<R> submit(std::function<R()> job) {
    auto task = std::make_shared<std::packaged_task<R()>>(std::move(job));
    std::future<R> result = task->get_future();
    enqueue([task] { (*task)(); });
    return result;
  }

 private:
  void enqueue(std::function<void()> job);
  void run();

  std::mutex mutex_;
  std::condition_variable wake_;
  std::deque<std::function<void()>> jobs_;
  bool stopping_ = false;
  std::vector<std::thread> threads_;
};

}  // namespace fcvio::odometry
