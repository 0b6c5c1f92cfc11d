#pragma once
// A transport delay of a whole number of ticks, in storage allocated once:
// the value out at step k is the value in at step k - N (N = 0: the value
// in). Before N values have gone in, the initial value comes out.
#include <cstddef>
#include <string>
#include <vector>

namespace hsim::control_system {

template <class T>
class TickDelay {
 public:
  explicit TickDelay(std::size_t ticks = 0, const T& initial = T{}) : buf_(ticks + 1, initial) {}

  // In goes this step's value, out comes the one from `ticks()` steps ago.
  const T& step(const T& in) noexcept {
    buf_[w_] = in;
    w_ = w_ + 1 == buf_.size() ? 0 : w_ + 1;
    return buf_[w_];  // the oldest: written `ticks()` steps ago, overwritten next
  }
  // Every slot to `value` (a restart).
  void fill(const T& value) noexcept {
    for (T& v : buf_) v = value;
  }
  std::size_t ticks() const noexcept { return buf_.size() - 1; }

 private:
  std::vector<T> buf_;
  std::size_t w_ = 0;
};

// A delay in seconds as a whole number of ticks of dt_s: false (and `why`)
// unless delay_s >= 0 and delay_s / dt_s is within 1e-6 of an integer (at
// most 10 s).
bool delay_ticks(double delay_s, double dt_s, std::size_t& ticks, std::string& why);

}  // namespace hsim::control_system
