#pragma once
// A run as a C++20 coroutine, so that many runs can share one thread and one world: a run waits at
// each tick its link's shared world has not made yet (link::TickGate), and the world resumes it
// when it has. With a link of its own (every link but a SimLink in a plant::SimWorld) a run never
// waits, and run_sync() runs it to the end on the spot: the same code, the same numbers.
//
// Task<T> is lazy (it starts when started or awaited), and awaiting one runs it with symmetric
// transfer: when it ends, the task that awaited it goes on.

#include <coroutine>
#include <exception>
#include <optional>
#include <stdexcept>
#include <utility>

#include "omni/link/robot_link.hpp"

namespace omni::bench {

template <typename T>
class [[nodiscard]] Task {
 public:
  struct promise_type {
    std::optional<T> value;
    std::exception_ptr error;
    std::coroutine_handle<> continuation;

    Task get_return_object() noexcept {
      return Task(std::coroutine_handle<promise_type>::from_promise(*this));
    }
    std::suspend_always initial_suspend() const noexcept { return {}; }
    struct FinalAwaiter {
      bool await_ready() const noexcept { return false; }
      std::coroutine_handle<> await_suspend(std::coroutine_handle<promise_type> h) const noexcept {
        const std::coroutine_handle<> next = h.promise().continuation;
        return next ? next : std::noop_coroutine();
      }
      void await_resume() const noexcept {}
    };
    FinalAwaiter final_suspend() const noexcept { return {}; }
    template <typename U>
    void return_value(U&& v) {
      value.emplace(std::forward<U>(v));
    }
    void unhandled_exception() noexcept { error = std::current_exception(); }
  };

  Task(Task&& other) noexcept : h_(std::exchange(other.h_, {})) {}
  Task& operator=(Task&& other) noexcept {
    if (this != &other) {
      if (h_) {
        h_.destroy();
      }
      h_ = std::exchange(other.h_, {});
    }
    return *this;
  }
  Task(const Task&) = delete;
  Task& operator=(const Task&) = delete;
  ~Task() {
    if (h_) {
      h_.destroy();
    }
  }

  // Awaited in another task: runs this one; the awaiting task goes on when it is over.
  bool await_ready() const noexcept { return false; }
  std::coroutine_handle<> await_suspend(std::coroutine_handle<> awaiting) noexcept {
    h_.promise().continuation = awaiting;
    return h_;
  }
  T await_resume() { return take(); }

  /// Runs it until it waits for a tick or is over.
  void start() { h_.resume(); }
  [[nodiscard]] bool done() const noexcept { return h_.done(); }
  /// The result of a task that is over (its exception, if it threw).
  T take() {
    promise_type& p = h_.promise();
    if (p.error) {
      std::rethrow_exception(p.error);
    }
    return std::move(*p.value);
  }
  /// Runs it to the end on this thread: for a task whose links never wait.
  T run_sync() {
    start();
    if (!done()) {
      throw std::logic_error("a run waited for a tick of a shared world that nothing steps");
    }
    return take();
  }

 private:
  explicit Task(std::coroutine_handle<promise_type> h) noexcept : h_(h) {}
  std::coroutine_handle<promise_type> h_;
};

/// co_await next_tick(link, tick): link.next(tick), once the link's shared world has made the tick
/// (at once for a link of its own).
struct NextTick {
  link::RobotLink& link;
  link::TickSample& tick;
  bool await_ready() const noexcept {
    const link::TickGate* gate = link.tick_gate();
    return gate == nullptr || gate->ready;
  }
  void await_suspend(std::coroutine_handle<> waiting) const noexcept { link.tick_gate()->waiting = waiting; }
  link::LinkStatus await_resume() const { return link.next(tick); }
};

inline NextTick next_tick(link::RobotLink& link, link::TickSample& tick) noexcept { return {link, tick}; }

}  // namespace omni::bench
