#pragma once
// Input age at the dynamics task: the step's time minus the kernel receive
// time of the newest input in the sample it used. Recorded once per step,
// fixed storage (10 us bins up to 200 ms, one overflow bin), no allocation.
#include <algorithm>
#include <array>
#include <cstdint>
#include <memory>
#include <vector>

#include "hal/inceptors/inceptor_sample.hpp"
#include "rt/time.hpp"

namespace hsim::hal {

class InputAgeStats {
 public:
  static constexpr rt::Nanos kBinNs = 10'000;
  static constexpr std::size_t kBins = 20'000;

  // Counts the age of the newest input in `s` at `step_ns`; samples without
  // any input yet are skipped. Returns the age (or -1 when skipped).
  rt::Nanos record(const InceptorSample& s, rt::Nanos step_ns) noexcept {
    if (s.t_kernel_ns <= 0) return -1;
    const rt::Nanos age = step_ns - s.t_kernel_ns;
    add(age);
    return age;
  }
  void add(rt::Nanos age) noexcept {
    if (age < 0) {
      ++negative_;
      age = 0;
    }
    const auto bin = static_cast<std::size_t>(age / kBinNs);
    if (bin < kBins) {
      ++bins_[bin];
    } else {
      ++overflow_;
    }
    ++count_;
    if (age > max_) max_ = age;
    sum_ += static_cast<double>(age);
  }
  std::uint64_t count() const noexcept { return count_; }
  std::uint64_t bin(std::size_t i) const noexcept { return i < kBins ? bins_[i] : 0; }  // [i, i + 1) x kBinNs
  std::uint64_t overflow() const noexcept { return overflow_; }
  // Upper edge of the bin holding quantile q (0..1); -1 if empty; INT64_MAX if in the overflow bin.
  rt::Nanos quantile_ns(double q) const noexcept {
    if (count_ == 0) return -1;
    const auto want = static_cast<std::uint64_t>(q * static_cast<double>(count_ - 1)) + 1;
    std::uint64_t seen = 0;
    for (std::size_t i = 0; i < kBins; ++i) {
      seen += bins_[i];
      if (seen >= want) return static_cast<rt::Nanos>(i + 1) * kBinNs;
    }
    return INT64_MAX;
  }
  rt::Nanos max_ns() const noexcept { return max_; }
  double mean_ns() const noexcept { return count_ != 0 ? sum_ / static_cast<double>(count_) : 0.0; }
  std::uint64_t negative() const noexcept { return negative_; }  // clock mismatch indicator

 private:
  std::array<std::uint32_t, kBins> bins_{};
  std::uint64_t overflow_ = 0;
  std::uint64_t count_ = 0;
  std::uint64_t negative_ = 0;
  rt::Nanos max_ = 0;
  double sum_ = 0.0;
};

// The input age the dynamics task sees: per rig device, the step's read
// minus the kernel receive time of that device's newest input, every step;
// and, for the newest input of each new sample, at the first step that reads
// it. Storage is sized at construction; add() allocates nothing.
class InputAgeMeter {
 public:
  explicit InputAgeMeter(std::size_t devices)
      : per_device_(std::min(devices, kMaxDevices)), first_read_(std::make_unique<InputAgeStats>()) {}

  void add(const InceptorSample& is, rt::Nanos read_ns) noexcept {
    std::array<rt::Nanos, kMaxDevices> newest{};
    for (const AxisChannel& ch : is.axes) {
      if (ch.updates == 0 || ch.device >= per_device_.size()) continue;
      newest[ch.device] = std::max(newest[ch.device], ch.t_kernel_ns);
    }
    for (std::size_t d = 0; d < per_device_.size(); ++d) {
      if (newest[d] > 0) per_device_[d].add(read_ns - newest[d]);
    }
    if (is.seq != last_seq_ && is.t_kernel_ns > 0) {
      last_seq_ = is.seq;
      first_read_->add(read_ns - is.t_kernel_ns);
    }
  }

  std::size_t devices() const noexcept { return per_device_.size(); }
  const InputAgeStats* device(std::size_t d) const noexcept {
    return d < per_device_.size() ? &per_device_[d] : nullptr;
  }
  const InputAgeStats& first_read() const noexcept { return *first_read_; }

 private:
  std::vector<InputAgeStats> per_device_;
  std::unique_ptr<InputAgeStats> first_read_;
  std::uint64_t last_seq_ = 0;
};

}  // namespace hsim::hal
