// rhp::core — FixedVector<T, N>: a vector with its capacity in the type, for
// per-frame outputs (action events of a tick, channels of a motion). Never
// allocates; push_back into a full vector returns false and changes nothing.
#pragma once

#include <array>
#include <cstddef>
#include <span>

#include "rhp/core/assert.h"

namespace rhp {

template <typename T, std::size_t Capacity>
class FixedVector {
 public:
  static constexpr std::size_t capacity() { return Capacity; }
  std::size_t size() const { return size_; }
  bool empty() const { return size_ == 0; }
  bool full() const { return size_ == Capacity; }

  [[nodiscard]] bool push_back(const T& v) {
    if (full()) return false;
    items_[size_++] = v;
    return true;
  }
  void erase(std::size_t i) {
    RHP_ASSERT(i < size_, "FixedVector::erase index out of range");
    for (std::size_t k = i + 1; k < size_; ++k) items_[k - 1] = items_[k];
    items_[--size_] = T{};
  }
  void clear() {
    for (std::size_t i = 0; i < size_; ++i) items_[i] = T{};
    size_ = 0;
  }
  T& operator[](std::size_t i) {
    RHP_ASSERT(i < size_, "FixedVector index out of range");
    return items_[i];
  }
  const T& operator[](std::size_t i) const {
    RHP_ASSERT(i < size_, "FixedVector index out of range");
    return items_[i];
  }
  T* begin() { return items_.data(); }
  T* end() { return items_.data() + size_; }
  const T* begin() const { return items_.data(); }
  const T* end() const { return items_.data() + size_; }
  std::span<const T> span() const { return {items_.data(), size_}; }

 private:
  std::array<T, Capacity> items_{};
  std::size_t size_ = 0;
};

}  // namespace rhp
