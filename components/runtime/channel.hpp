// A single-writer, single-reader sample channel that neither allocates nor blocks after construction.
//
// Samples live in a pool of capacity + 2 slots; the slots themselves never move. What travels between
// the two threads is slot indices, through two wait-free rings of atomics:
//   queue  (writer -> reader): indices of written samples, oldest first, at most `capacity`;
//   spares (reader -> writer): indices the reader has finished copying.
// The writer owns one working slot, the reader at most one; a slot is never shared, so a sample is copied
// with its own assignment operator (no torn reads, any copyable T). A circular buffer drops its oldest
// sample by taking the queue's tail index back with a compare-and-swap the reader's pop also uses.
#pragma once
#include <atomic>
#include <cstdint>
#include <memory>
#include <vector>

#include "runtime/conn_policy.hpp"

namespace safedoor {

template <typename T>
class Channel {
 public:
  explicit Channel(ConnPolicy policy)
      : policy_(normalise(policy)),
        capacity_(policy_.size),
        slots_(capacity_ + 2),
        queue_(new std::atomic<uint32_t>[capacity_]),
        spares_(new std::atomic<uint32_t>[capacity_ + 2]) {
    // Slot 0 is the writer's working slot; the rest start as spares.
    working_ = 0;
    for (uint32_t i = 1; i < capacity_ + 2; ++i) spares_[i - 1].store(i, std::memory_order_relaxed);
    spare_head_.store(capacity_ + 1, std::memory_order_relaxed);
  }

  Channel(const Channel&) = delete;
  Channel& operator=(const Channel&) = delete;

  const ConnPolicy& policy() const { return policy_; }

  // Writer side. Returns false only for a full Buffer (the sample is refused, and counted).
  bool push(const T& sample) noexcept {
    uint64_t head = head_.load(std::memory_order_relaxed);
    uint64_t tail = tail_.load(std::memory_order_acquire);
    if (head - tail >= capacity_) {
      if (policy_.type == ConnType::Buffer) {
        refused_.fetch_add(1, std::memory_order_relaxed);
        return false;
      }
      // Data and CircularBuffer: take the oldest sample back, unless the reader just took it.
      uint32_t idx = queue_[tail % capacity_].load(std::memory_order_relaxed);
      if (tail_.compare_exchange_strong(tail, tail + 1, std::memory_order_acq_rel)) {
        dropped_.fetch_add(1, std::memory_order_relaxed);
        local_spares_[local_count_++] = idx;
      }
    }
    slots_[working_] = sample;
    queue_[head % capacity_].store(working_, std::memory_order_relaxed);
    head_.store(head + 1, std::memory_order_release);
    working_ = take_spare();
    return true;
  }

  // Reader side. Copies the oldest unread sample into `out`; false when there is none.
  bool pop(T& out) noexcept {
    uint64_t tail = tail_.load(std::memory_order_relaxed);
    for (;;) {
      uint64_t head = head_.load(std::memory_order_acquire);
      if (tail == head) return false;
      uint32_t idx = queue_[tail % capacity_].load(std::memory_order_relaxed);
      if (tail_.compare_exchange_weak(tail, tail + 1, std::memory_order_acq_rel)) {
        out = slots_[idx];
        give_spare(idx);
        return true;
      }
      // The writer dropped that sample meanwhile: `tail` now holds the new value, try again.
    }
  }

  uint64_t refused() const { return refused_.load(std::memory_order_relaxed); }
  uint64_t dropped() const { return dropped_.load(std::memory_order_relaxed); }
  std::size_t pending() const {
    return static_cast<std::size_t>(head_.load(std::memory_order_acquire) -
                                    tail_.load(std::memory_order_acquire));
  }

 private:
  static ConnPolicy normalise(ConnPolicy p) {
    if (p.type == ConnType::Data || p.size == 0) p.size = 1;
    return p;
  }

  uint32_t take_spare() noexcept {
    if (local_count_ > 0) return local_spares_[--local_count_];
    // By the slot count argument above a spare is always there: capacity + 2 slots, at most
    // capacity - 1 queued when the writer reaches here without dropping, one held by the reader.
    uint64_t t = spare_tail_.load(std::memory_order_relaxed);
    while (t == spare_head_.load(std::memory_order_acquire)) {
    }
    uint32_t idx = spares_[t % (capacity_ + 2)].load(std::memory_order_relaxed);
    spare_tail_.store(t + 1, std::memory_order_release);
    return idx;
  }

  void give_spare(uint32_t idx) noexcept {
    uint64_t h = spare_head_.load(std::memory_order_relaxed);
    spares_[h % (capacity_ + 2)].store(idx, std::memory_order_relaxed);
    spare_head_.store(h + 1, std::memory_order_release);
  }

  ConnPolicy policy_;
  std::size_t capacity_;
  std::vector<T> slots_;
  std::unique_ptr<std::atomic<uint32_t>[]> queue_;
  std::unique_ptr<std::atomic<uint32_t>[]> spares_;
  alignas(64) std::atomic<uint64_t> head_{0};
  alignas(64) std::atomic<uint64_t> tail_{0};
  alignas(64) std::atomic<uint64_t> spare_head_{0};
  std::atomic<uint64_t> spare_tail_{0};
  // Writer-private state.
  uint32_t working_ = 0;
  uint32_t local_spares_[2] = {0, 0};
  uint32_t local_count_ = 0;
  std::atomic<uint64_t> refused_{0};
  std::atomic<uint64_t> dropped_{0};
};

}  // namespace safedoor
