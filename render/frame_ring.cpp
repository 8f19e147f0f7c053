#include "render/frame_ring.h"

namespace vkg::render {

FrameRing::FrameRing(uint32_t slots, std::function<void(int64_t, uint32_t)> consume)
    : consume_(std::move(consume)), busy_(slots, false), worker_([this] { work(); }) {}

FrameRing::~FrameRing() {
  stop();
}

void FrameRing::work() {
  for (;;) {
    std::pair<int64_t, uint32_t> item;
    {
      std::unique_lock lock(mutex_);
      changed_.wait(lock, [&] { return !ready_.empty() || done_ || failure_; });
      if (ready_.empty() || failure_) return;
      item = ready_.front();
      ready_.pop_front();
    }
    try {
      consume_(item.first, item.second);
    } catch (...) {
      std::lock_guard lock(mutex_);
      failure_ = std::current_exception();
    }
    {
      std::lock_guard lock(mutex_);
      busy_[item.second] = false;
    }
    changed_.notify_all();
  }
}

bool FrameRing::acquire(uint32_t slot) {
  std::unique_lock lock(mutex_);
  changed_.wait(lock, [&] { return !busy_[slot] || failure_; });
  if (failure_) return false;
  busy_[slot] = true;
  return true;
}

void FrameRing::hand_over(int64_t frame, uint32_t slot) {
  {
    std::lock_guard lock(mutex_);
    ready_.emplace_back(frame, slot);
  }
  changed_.notify_all();
}

bool FrameRing::failed() {
  std::lock_guard lock(mutex_);
  return bool(failure_);
}

void FrameRing::fail(std::exception_ptr failure) {
  std::lock_guard lock(mutex_);
  if (!failure_) failure_ = std::move(failure);
}

void FrameRing::stop() {
  {
    std::lock_guard lock(mutex_);
    done_ = true;
  }
  changed_.notify_all();
  if (worker_.joinable()) worker_.join();
}

void FrameRing::finish() {
  stop();
  if (failure_) std::rethrow_exception(failure_);
}

}  // namespace vkg::render
