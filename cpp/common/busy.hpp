// The thread rule of objects whose long calls release the GIL: one call at a
// time per object. A call made while another thread is inside a guarded call of the same object
// throws std::runtime_error ("Helicopter is busy: step() while run() runs in another thread"),
// which pybind11 raises as RuntimeError, instead of racing on the object's state. This is the
// rule ClosedLoop follows for run() / step_frame() (sim/closed_loop.hpp).
//
// Use: a call that changes the object holds a BusyGuard for its whole length; a call that only
// reads the changing state calls BusyFlag::check() first. Calls of the same object on the same
// thread do not nest a guard (a guarded call uses the unguarded private parts). A copy of an
// object starts idle, and assigning to an object keeps its own flag.
#pragma once

#include <atomic>
#include <stdexcept>
#include <string>

namespace snaphover {

class BusyFlag {
 public:
  BusyFlag() = default;
  BusyFlag(const BusyFlag&) noexcept {}
  BusyFlag& operator=(const BusyFlag&) noexcept { return *this; }

  bool busy() const noexcept { return holder_.load(std::memory_order_acquire) != nullptr; }
  // Throws if a guarded call of `object` is in progress (on another thread).
  void check(const char* object, const char* call) const {
    const char* holder = holder_.load(std::memory_order_acquire);
    if (holder) throw_busy(object, call, holder);
  }

 private:
  friend class BusyGuard;
  [[noreturn]] static void throw_busy(const char* object, const char* call, const char* holder) {
    throw std::runtime_error(std::string(object) + " is busy: " + call + " while " + holder +
                             " runs in another thread (one call at a time per " + object + ")");
  }
  std::atomic<const char*> holder_{nullptr};  // the guarded call in progress, null when idle
};

// Marks `flag` busy with `call` for its lifetime, or throws if another call holds it.
class BusyGuard {
 public:
  BusyGuard(BusyFlag& flag, const char* object, const char* call) : flag_(flag) {
    const char* expected = nullptr;
    if (!flag.holder_.compare_exchange_strong(expected, call, std::memory_order_acq_rel))
      BusyFlag::throw_busy(object, call, expected);
  }
  ~BusyGuard() { flag_.holder_.store(nullptr, std::memory_order_release); }
  BusyGuard(const BusyGuard&) = delete;
  BusyGuard& operator=(const BusyGuard&) = delete;

 private:
  BusyFlag& flag_;
};

}  // namespace snaphover
