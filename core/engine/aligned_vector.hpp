// A contiguous array whose storage is 64-byte aligned and padded to a whole number of
// cache lines, so SIMD loops may read a full vector past the last element.
#pragma once

#include <algorithm>
#include <cstddef>
#include <cstring>
#include <memory>
#include <new>
#include <span>
#include <type_traits>

namespace interphase {

inline constexpr std::size_t simd_alignment = 64;

template <class T>
class AlignedVector {
  static_assert(std::is_trivially_copyable_v<T>, "AlignedVector holds trivially copyable values only");

 public:
  using value_type = T;
  /// Elements per 64-byte line: capacities are rounded up to a multiple of this.
  static constexpr std::size_t padding = simd_alignment / sizeof(T) > 0 ? simd_alignment / sizeof(T) : 1;

  AlignedVector() = default;
  explicit AlignedVector(std::size_t n, T value = T{}) { resize(n, value); }
  AlignedVector(const AlignedVector& other) { *this = other; }
  AlignedVector(AlignedVector&& other) noexcept { swap(other); }
  AlignedVector& operator=(const AlignedVector& other) {
    if (this != &other) {
      reserve_exact(other.size_);
      size_ = other.size_;
      if (size_ > 0) std::memcpy(data_.get(), other.data_.get(), size_ * sizeof(T));
    }
    return *this;
  }
  AlignedVector& operator=(AlignedVector&& other) noexcept {
    swap(other);
    return *this;
  }

  void swap(AlignedVector& other) noexcept {
    std::swap(data_, other.data_);
    std::swap(size_, other.size_);
    std::swap(capacity_, other.capacity_);
  }

  [[nodiscard]] std::size_t size() const noexcept { return size_; }
  [[nodiscard]] std::size_t capacity() const noexcept { return capacity_; }
  [[nodiscard]] bool empty() const noexcept { return size_ == 0; }
  T* data() noexcept { return data_.get(); }
  const T* data() const noexcept { return data_.get(); }
  T& operator[](std::size_t i) noexcept { return data_.get()[i]; }
  const T& operator[](std::size_t i) const noexcept { return data_.get()[i]; }
  T* begin() noexcept { return data(); }
  T* end() noexcept { return data() + size_; }
  const T* begin() const noexcept { return data(); }
  const T* end() const noexcept { return data() + size_; }
  std::span<T> span() noexcept { return {data(), size_}; }
  std::span<const T> span() const noexcept { return {data(), size_}; }

  void clear() noexcept { size_ = 0; }

  /// Grows by half at least, so n calls of resize(size() + 1) cost O(n). Past the size the
  /// storage holds zeros or earlier values, never garbage: padded SIMD reads see defined numbers.
  void resize(std::size_t n, T value = T{}) {
    if (n > capacity_) grow(std::max(n, capacity_ + capacity_ / 2));
    if (n > size_) std::fill(data() + size_, data() + n, value);
    size_ = n;
  }

  /// Capacity for at least n elements (rounded up to whole lines), so filling to n moves nothing.
  void reserve(std::size_t n) {
    if (n > capacity_) grow(n);
  }

  /// Gives back the capacity beyond the size (rounded up to whole lines).
  void shrink_to_fit() {
    if (round_up(size_) < capacity_) grow(size_);
  }

  void push_back(const T& value) {
    if (size_ == capacity_) grow(std::max<std::size_t>(size_ + 1, 2 * capacity_));
    data_.get()[size_++] = value;
  }

  /// Bytes held, padding included.
  [[nodiscard]] std::size_t bytes() const noexcept { return capacity_ * sizeof(T); }

 private:
  struct Free {
    void operator()(T* p) const noexcept { ::operator delete[](p, std::align_val_t{simd_alignment}); }
  };

  static std::size_t round_up(std::size_t n) { return (n + padding - 1) / padding * padding; }

  void reserve_exact(std::size_t n) {
    if (n <= capacity_) return;
    const std::size_t cap = round_up(n);
    data_.reset(static_cast<T*>(::operator new[](cap * sizeof(T), std::align_val_t{simd_alignment})));
    capacity_ = cap;
    std::memset(static_cast<void*>(data_.get()), 0, cap * sizeof(T));
  }

  /// Moves the elements to fresh zeroed storage of round_up(n) >= size elements.
  void grow(std::size_t n) {
    const std::size_t cap = round_up(n);
    if (cap == 0) {
      data_.reset();
      capacity_ = 0;
      return;
    }
    std::unique_ptr<T[], Free> fresh(
        static_cast<T*>(::operator new[](cap * sizeof(T), std::align_val_t{simd_alignment})));
    std::memset(static_cast<void*>(fresh.get()), 0, cap * sizeof(T));
    if (size_ > 0) std::memcpy(fresh.get(), data_.get(), size_ * sizeof(T));
    data_ = std::move(fresh);
    capacity_ = cap;
  }

  std::unique_ptr<T[], Free> data_;
  std::size_t size_ = 0;
  std::size_t capacity_ = 0;
};

/// Bytes a vector (std::vector or AlignedVector) holds, its spare capacity included.
template <class Vector>
[[nodiscard]] std::size_t capacity_bytes(const Vector& v) noexcept {
  return v.capacity() * sizeof(typename Vector::value_type);
}

/// Empties a vector and gives its storage back: `v = {}` or clear() would keep the capacity.
template <class Vector>
void release_storage(Vector& v) noexcept {
  Vector().swap(v);
}

}  // namespace interphase
