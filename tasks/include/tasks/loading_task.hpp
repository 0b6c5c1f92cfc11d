#pragma once
// The control loader's task, at the `[loading.link] rate_hz`: the spring
// centre (the AFCS parallel-trim positions for back-driven sticks; with
// spring-centred ones the automatic pilot's stick plus the trim while it
// flies, the stick's own centre while a human flies) in metres, with the
// feel parameters, as an HSCL command; the loader's reports come back
// through hal::LoaderInceptorSource and an hal::InceptorHub (stale after
// 50 ms without a report) and are published as the loader's inceptor sample,
// which the control selection reads. Publishes LoadingReport.
#include <array>
#include <cstdint>

#include "config/motion_config.hpp"
#include "hal/inceptors/inceptor_hub.hpp"
#include "hal/loading/loader_inceptor_source.hpp"
#include "rt/executive.hpp"
#include "rt/latest.hpp"
#include "tasks/messages.hpp"

namespace hsim::tasks {

class LoadingTask final : public rt::Task {
 public:
  struct Io {
    const rt::Latest<AfcsOut>& afcs_sub;
    const rt::Latest<SelectionOut>& selection_sub;
    rt::Latest<hal::InceptorSample>& loader_inceptor_pub;
    rt::Latest<LoadingReport>& loading_report_pub;
  };
  // `open_link`: open the UDP link (real clock). `backdriven`: the AFCS's
  // sticks are back-driven (afcs::Params::backdriven_sticks). Throws
  // std::runtime_error if the link cannot open.
  LoadingTask(const config::LoadingConfig& c, double tick_s, bool open_link, bool backdriven,
              const std::array<double, 4>& trim_stick, Io io);

  void step(const rt::TickContext& ctx) noexcept override;

  // The task rate nearest the configured link rate that stays in 50..400 Hz.
  static std::uint32_t divisor_for(double rate_hz, double tick_s) noexcept;
  std::uint32_t divisor() const noexcept { return divisor_; }

 private:
  static std::array<hal::LoaderTravel, hal::kLoaderAxes> travel(const config::LoadingConfig& c) noexcept;

  config::LoadingConfig cfg_;
  std::uint32_t divisor_;
  bool real_clock_;
  bool backdriven_;
  Io io_;
  hal::LoaderInceptorSource source_;
  hal::InceptorHub hub_;
  LoadingReport report_{};
  std::array<double, 4> trim_stick_;
  std::array<double, hal::kLoaderAxes> centre_{};  // spring centre of the sticks (additive trim, human flying)
  std::array<bool, hal::kLoaderAxes> aligned_{};   // the loader has reached the spring centre once
};

}  // namespace hsim::tasks
