// Worker threads that take point indices from a source and queue the finished records, for the
// thread executor and for rank 0 of the MPI executor (which computes too).
#ifndef PHM_SWEEP_DETAIL_LOCAL_POOL_HPP
#define PHM_SWEEP_DETAIL_LOCAL_POOL_HPP

#include <phm/sweep/run.hpp>

#include <chrono>
#include <condition_variable>
#include <deque>
#include <functional>
#include <mutex>
#include <optional>
#include <thread>
#include <vector>

namespace phm::sweep::detail {

class LocalPool {
 public:
  /// `take()` gives the next index or nothing (then the thread ends); it is called under the
  /// pool's lock, so it may use unsynchronised state shared with the owner's own hand-outs
  /// only through with_lock().
  LocalPool(unsigned threads, std::function<std::optional<std::size_t>()> take, const PointTask& task)
      : take_(std::move(take)), running_(threads) {
    for (unsigned t = 0; t < threads; ++t) threads_.emplace_back([this, &task] { work(task); });
  }
  ~LocalPool() {
    stop();
    for (auto& t : threads_) t.join();
  }
  LocalPool(const LocalPool&) = delete;
  LocalPool& operator=(const LocalPool&) = delete;

  /// A finished record, waiting at most `timeout`; nothing when none came.
  std::optional<PointRecord> pop(std::chrono::milliseconds timeout) {
    std::unique_lock lock(mutex_);
    done_cv_.wait_for(lock, timeout, [this] { return !done_.empty() || running_ == 0; });
    if (done_.empty()) return std::nullopt;
    PointRecord r = std::move(done_.front());
    done_.pop_front();
    return r;
  }
  /// Every thread has ended and every record was popped.
  [[nodiscard]] bool finished() {
    const std::scoped_lock lock(mutex_);
    return running_ == 0 && done_.empty();
  }
  /// No more indices are taken (threads end after their current point).
  void stop() {
    const std::scoped_lock lock(mutex_);
    stopped_ = true;
  }
  /// Run `f` under the lock that serialises take() (for an owner sharing its index source).
  template <class F>
  auto with_lock(F&& f) {
    const std::scoped_lock lock(mutex_);
    return f();
  }

 private:
  void work(const PointTask& task) {
    for (;;) {
      std::optional<std::size_t> index;
      {
        const std::scoped_lock lock(mutex_);
        if (!stopped_) index = take_();
        if (!index) {
          --running_;
          done_cv_.notify_all();
          return;
        }
      }
      PointRecord record = task(*index);
      const std::scoped_lock lock(mutex_);
      done_.push_back(std::move(record));
      done_cv_.notify_all();
    }
  }

  std::function<std::optional<std::size_t>()> take_;
  std::mutex mutex_;
  std::condition_variable done_cv_;
  std::deque<PointRecord> done_;
  unsigned running_;
  bool stopped_ = false;
  std::vector<std::thread> threads_;
};

}  // namespace phm::sweep::detail

#endif  // PHM_SWEEP_DETAIL_LOCAL_POOL_HPP
