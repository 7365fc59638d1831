#include "dobcsim/runtime/endpoint.h"

namespace dobcsim::runtime {

void Inbox::set_handler(Handler handler) {
  std::unique_lock lock(handler_mutex_);
  handler_ = std::move(handler);
  has_handler_.store(static_cast<bool>(handler_), std::memory_order_release);
}

void Inbox::push(Event event) {
  if (has_handler_.load(std::memory_order_acquire)) {
    std::shared_lock lock(handler_mutex_);
    if (handler_ && handler_(event)) return;
  }
  enqueue(std::move(event));
}

void Inbox::enqueue(Event event) {
  {
    std::lock_guard lock(mutex_);
    events_.push_back(std::move(event));
  }
  ready_.notify_one();
}

std::optional<Event> Inbox::take_locked() {
  if (head_ == events_.size()) return std::nullopt;
  Event e = std::move(events_[head_++]);
  if (head_ == events_.size()) {
    events_.clear();
    head_ = 0;
  } else if (head_ >= 1024 && 2 * head_ >= events_.size()) {  // a long backlog: drop the taken front
    events_.erase(events_.begin(), events_.begin() + static_cast<std::ptrdiff_t>(head_));
    head_ = 0;
  }
  return e;
}

std::optional<Event> Inbox::pop_until(std::chrono::steady_clock::time_point deadline) {
  std::unique_lock lock(mutex_);
  ready_.wait_until(lock, deadline, [this] { return head_ < events_.size() || woken_; });
  woken_ = false;
  return take_locked();
}

void Inbox::wake() {
  {
    std::lock_guard lock(mutex_);
    woken_ = true;
  }
  ready_.notify_one();
}

std::optional<Event> Inbox::try_pop() {
  std::lock_guard lock(mutex_);
  return take_locked();
}

}  // namespace dobcsim::runtime
