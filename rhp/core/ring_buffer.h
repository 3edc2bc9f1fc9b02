// rhp::core — RingBuffer<T, N>: a bounded FIFO with its capacity in the type.
// Never allocates; pushing into a full buffer is refused (returns false), so
// the caller decides whether to drop the new item or the oldest.
#pragma once

#include <array>
#include <cstddef>

#include "rhp/core/assert.h"

namespace rhp {

template <typename T, std::size_t Capacity>
class RingBuffer {
  static_assert(Capacity > 0, "RingBuffer needs a capacity");

 public:
  static constexpr std::size_t capacity() { return Capacity; }
  std::size_t size() const { return size_; }
  bool empty() const { return size_ == 0; }
  bool full() const { return size_ == Capacity; }

  [[nodiscard]] bool push_back(const T& value) {
    if (full()) return false;
    items_[(head_ + size_) % Capacity] = value;
    ++size_;
    return true;
  }
  // Drops the oldest item when full; returns true if one was dropped.
  bool push_back_overwrite(const T& value) {
    if (!full()) {
      (void)push_back(value);
      return false;
    }
    items_[head_] = value;
    head_ = (head_ + 1) % Capacity;
    return true;
  }
  void pop_front() {
    RHP_ASSERT(!empty(), "RingBuffer::pop_front on an empty buffer");
    items_[head_] = T{};
    head_ = (head_ + 1) % Capacity;
    --size_;
  }
  T& front() { return (*this)[0]; }
  const T& front() const { return (*this)[0]; }
  T& back() { return (*this)[size_ - 1]; }
  const T& back() const { return (*this)[size_ - 1]; }
  // Index 0 is the oldest item.
  T& operator[](std::size_t i) {
    RHP_ASSERT(i < size_, "RingBuffer index out of range");
    return items_[(head_ + i) % Capacity];
  }
  const T& operator[](std::size_t i) const {
    RHP_ASSERT(i < size_, "RingBuffer index out of range");
    return items_[(head_ + i) % Capacity];
  }
  void clear() {
    while (!empty()) pop_front();
  }

 private:
  std::array<T, Capacity> items_{};
  std::size_t head_ = 0;
  std::size_t size_ = 0;
};

}  // namespace rhp
