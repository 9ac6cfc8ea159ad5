/// \file read_ahead.hpp
/// \brief Reading a file a block ahead on a second thread, so that parsing one block overlaps the work on the one
/// before (the tool's streaming commands: read and parse on one core, compute and write on the other).
#pragma once

#include <array>
#include <condition_variable>
#include <cstddef>
#include <exception>
#include <functional>
#include <mutex>
#include <thread>
#include <utility>
#include <vector>

namespace rpr_tool {

/// \brief Items produced in blocks on a second thread, consumed in order on the calling one.
///
/// The producer fills one block at a time while the consumer works on an earlier one (three blocks in turn: the
/// memory is three blocks, whatever the length of the input). If the producer throws, the items it produced before
/// are still delivered, then next() rethrows its exception: errors come in the order of the input. The destructor
/// stops the producer after the block it is filling and joins it.
/// \tparam T the item type (default-constructible, assignable).
template <class T> class ReadAhead {
 public:
  /// Assigns the next item to its argument and returns true, or returns false at the end of the input; may throw.
  using Producer = std::function<bool(T& item)>;

  /// \brief Starts the producer on a second thread.
  /// \param produce the producer.
  /// \param block_size items per block (> 0).
  ReadAhead(Producer produce, std::size_t block_size) : produce_(std::move(produce)) {
    for (Slot& s : slots_) s.items.resize(block_size);
    thread_ = std::thread([this] { run(); });
  }
  ReadAhead(const ReadAhead&) = delete;
  ReadAhead& operator=(const ReadAhead&) = delete;
  ~ReadAhead() {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      stop_ = true;
    }
    changed_.notify_all();
    thread_.join();
  }

  /// \brief The next block's items: a pointer to the first and their number (0 at the end). Valid until the next
  /// call. Rethrows the producer's exception once the items before it have been delivered.
  std::pair<const T*, std::size_t> next() {
    std::unique_lock<std::mutex> lock(mutex_);
    if (consuming_) {  // the block handed out last time is free again
      slots_[head_].full = false;
      head_ = (head_ + 1) % slots_.size();
      consuming_ = false;
      changed_.notify_all();
    }
    changed_.wait(lock, [this] { return slots_[head_].full || finished_; });
    if (!slots_[head_].full) {
      if (error_) std::rethrow_exception(std::exchange(error_, nullptr));
      return {nullptr, 0};
    }
    consuming_ = true;
    return {slots_[head_].items.data(), slots_[head_].count};
  }

 private:
  struct Slot {
    std::vector<T> items;
    std::size_t count = 0;
    bool full = false;
  };

  void run() {
    std::size_t tail = 0;
    while (true) {
      {
        std::unique_lock<std::mutex> lock(mutex_);
        changed_.wait(lock, [&] { return !slots_[tail].full || stop_; });
        if (stop_) break;
      }
      Slot& slot = slots_[tail];
      std::exception_ptr error;
      std::size_t count = 0;
      bool more = true;
      try {
        while (count < slot.items.size() && (more = produce_(slot.items[count]))) ++count;
      } catch (...) {
        error = std::current_exception();
      }
      const bool last = error != nullptr || !more;
      {
        std::lock_guard<std::mutex> lock(mutex_);
        slot.count = count;
        slot.full = count > 0;
        error_ = error;
        finished_ = last;
      }
      changed_.notify_all();
      if (last) break;
      tail = (tail + 1) % slots_.size();
    }
  }

  Producer produce_;
  std::array<Slot, 3> slots_;
  std::size_t head_ = 0;
  bool consuming_ = false;
  bool stop_ = false, finished_ = false;
  std::exception_ptr error_;
  std::mutex mutex_;
  std::condition_variable changed_;
  std::thread thread_;
};

}  // namespace rpr_tool
