// The newest `capacity` values of a stream of samples (one per frame), for
// the medians a program prints at its end: a session that runs for days
// keeps a bounded window, not a value per frame (bench/soak.sh). Count() and
// Max() cover every value added.
#pragma once

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <vector>

#include "aura/Error.h"

namespace aura {

template <typename T>
class RecentSamples {
 public:
  static constexpr std::size_t kDefaultCapacity = std::size_t(1) << 16;

  explicit RecentSamples(std::size_t capacity = kDefaultCapacity) : capacity_(capacity) {
    AURA_ASSERT(capacity > 0, "aura::RecentSamples: capacity 0");
  }

  void Add(T value) {
    if (values_.size() < capacity_) {
      values_.push_back(value);
    } else {
      values_[next_] = value;  // over the oldest
      next_ = (next_ + 1) % capacity_;
    }
    max_ = count_ == 0 ? value : std::max(max_, value);
    ++count_;
  }

  // The kept values, at most capacity, in no particular order.
  const std::vector<T>& Values() const { return values_; }
  std::uint64_t Count() const { return count_; }
  T Max() const { return max_; }  // T{} before the first Add

 private:
  std::size_t capacity_;
  std::vector<T> values_;
  std::size_t next_ = 0;
  std::uint64_t count_ = 0;
  T max_{};
};

}  // namespace aura
