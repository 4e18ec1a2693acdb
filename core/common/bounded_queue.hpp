#pragma once
// A bounded multi-producer, multi-consumer FIFO between pipeline stages (frame decoding ->
// tracking, tracking -> window, keyframes -> matcher). A stage blocks on it or polls it, never
// on another stage's internals; close() ends the hand-off for both sides.
//
// - push() waits for room (wait_for_room() waits without pushing), try_push() does not, push_evicting() makes room by removing the oldest
//   item (for work whose value decays, like the matcher's stale keyframes);
// - pop() waits for an item and returns nullopt once the queue is closed and empty, so a consumer
//   loop `while (auto x = q.pop())` drains what was queued before close();
// - after close() every push fails and the item is not queued.
#include <condition_variable>
#include <cstddef>
#include <deque>
#include <mutex>
#include <optional>
#include <utility>
#include <vector>

namespace vti {

template <class T>
class BoundedQueue {
 public:
  explicit BoundedQueue(size_t capacity) : capacity_(capacity < 1 ? 1 : capacity) {}
  BoundedQueue(const BoundedQueue&) = delete;
  BoundedQueue& operator=(const BoundedQueue&) = delete;

  /// Waits for room; false (item not queued) once closed.
  bool push(T item) {
    std::unique_lock<std::mutex> lk(m_);
    not_full_.wait(lk, [&] { return closed_ || items_.size() < capacity_; });
    if (closed_) return false;
    items_.push_back(std::move(item));
    lk.unlock();
    not_empty_.notify_one();
    return true;
  }

  /// Waits until there is room or the queue is closed; false when closed. With one producer, a
  /// push() after it does not wait: the producer may do its expensive work (decoding a frame)
  /// only once it is wanted.
  bool wait_for_room() {
    std::unique_lock<std::mutex> lk(m_);
    not_full_.wait(lk, [&] { return closed_ || items_.size() < capacity_; });
    return !closed_;
  }

  /// Never waits; false when full or closed.
  bool try_push(T item) {
    {
      std::lock_guard<std::mutex> lk(m_);
      if (closed_ || items_.size() >= capacity_) return false;
      items_.push_back(std::move(item));
    }
    not_empty_.notify_one();
    return true;
  }

  /// Never waits: when full, the oldest item is removed to make room and returned. Returns
  /// nullopt when nothing was evicted; `accepted` (optional) is false when the queue was closed.
  std::optional<T> push_evicting(T item, bool* accepted = nullptr) {
    std::optional<T> evicted;
    {
      std::lock_guard<std::mutex> lk(m_);
      if (accepted) *accepted = !closed_;
      if (closed_) return evicted;
      if (items_.size() >= capacity_) {
        evicted = std::move(items_.front());
        items_.pop_front();
      }
      items_.push_back(std::move(item));
    }
    not_empty_.notify_one();
    return evicted;
  }

  /// Waits for an item; nullopt once closed and empty.
  std::optional<T> pop() {
    std::unique_lock<std::mutex> lk(m_);
    not_empty_.wait(lk, [&] { return closed_ || !items_.empty(); });
    return take(lk);
  }

  /// Never waits; nullopt when empty.
  std::optional<T> try_pop() {
    std::unique_lock<std::mutex> lk(m_);
    return take(lk);
  }

  /// Pushes fail from now on; waiting consumers wake and drain what is left.
  void close() {
    {
      std::lock_guard<std::mutex> lk(m_);
      closed_ = true;
    }
    not_empty_.notify_all();
    not_full_.notify_all();
  }

  /// Removes and returns every queued item (e.g. to account for requests dropped at shutdown).
  std::vector<T> drain() {
    std::vector<T> out;
    {
      std::lock_guard<std::mutex> lk(m_);
      for (auto& x : items_) out.push_back(std::move(x));
      items_.clear();
    }
    not_full_.notify_all();
    return out;
  }

  size_t size() const {
    std::lock_guard<std::mutex> lk(m_);
    return items_.size();
  }
  bool empty() const { return size() == 0; }
  bool closed() const {
    std::lock_guard<std::mutex> lk(m_);
    return closed_;
  }
  size_t capacity() const { return capacity_; }

 private:
  std::optional<T> take(std::unique_lock<std::mutex>& lk) {
    if (items_.empty()) return std::nullopt;
    std::optional<T> out(std::move(items_.front()));
    items_.pop_front();
    lk.unlock();
    not_full_.notify_one();
    return out;
  }

  const size_t capacity_;
  mutable std::mutex m_;
  std::condition_variable not_empty_, not_full_;
  std::deque<T> items_;
  bool closed_ = false;
};

}  // namespace vti
