#pragma once
// The hand-over between the thread that renders into a ring of slots and the worker that
// consumes them: slots go to the worker in the order handed over, and a slot is free again
// once consumed. The first failure, the consumer's or the renderer's, stops both.
#include <condition_variable>
#include <cstdint>
#include <deque>
#include <exception>
#include <functional>
#include <mutex>
#include <thread>
#include <utility>
#include <vector>

namespace vkg::render {

class FrameRing {
 public:
  // consume(frame index, slot) runs on the worker thread.
  FrameRing(uint32_t slots, std::function<void(int64_t, uint32_t)> consume);
  ~FrameRing();  // stops the worker once it has consumed what was handed over (at once on a
                 // failure)
  FrameRing(const FrameRing&) = delete;
  FrameRing& operator=(const FrameRing&) = delete;

  // Waits until `slot` is consumed and marks it busy; false once anything failed.
  bool acquire(uint32_t slot);
  void hand_over(int64_t frame, uint32_t slot);
  bool failed();
  // Records the renderer's failure (the first one wins).
  void fail(std::exception_ptr failure);
  // Consumes what was handed over, stops the worker, and rethrows the first failure.
  void finish();

 private:
  void work();
  void stop();

  std::function<void(int64_t, uint32_t)> consume_;
  std::mutex mutex_;
  std::condition_variable changed_;
  std::deque<std::pair<int64_t, uint32_t>> ready_;
  std::vector<bool> busy_;
  bool done_ = false;
  std::exception_ptr failure_;
  std::thread worker_;
};

}  // namespace vkg::render
