// The motion and loading tasks of the simulation (tasks/rig_tasks.hpp).
#include <time.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <stdexcept>

#include <fmt/format.h>

#include "hal/inceptor_hub.hpp"
#include "hal/loader_inceptor_source.hpp"
#include "hal/motion_link.hpp"
#include "rt/time.hpp"
#include "tasks/schedule.hpp"
#include "tasks/simulation.hpp"

namespace hsim::tasks {

using frames::Quat;
using frames::Vec3;

namespace {
constexpr std::size_t kMotionSpec = 0;
constexpr std::size_t kLoadingSpec = 1;

void sleep_until_ns(std::int64_t t) noexcept {
  timespec ts{};
  ts.tv_sec = static_cast<time_t>(t / 1'000'000'000);
  ts.tv_nsec = static_cast<long>(t % 1'000'000'000);
  while (clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &ts, nullptr) == EINTR) {
  }
}
}  // namespace

// ------------------------------------------------------------------ motion
class Simulation::Motion final : public rt::Task {
 public:
  Motion(Simulation& sim, const config::MotionConfig& c, double tick_s)
      : sim_(sim), cfg_(c), drive_(c.params), divisor_(c.divisor), period_s_(tick_s * c.divisor) {
    if (!sim.setup_.rig_links) return;
    const double task_rate_hz = 1.0 / period_s_;
    if (c.output.rate_hz > task_rate_hz * (1.0 + 1e-9)) {
      throw std::runtime_error(fmt::format(
          "motion.output.rate_hz: {:.1f} Hz is above the motion task rate {:.1f} Hz (divisor {}); lower it or set "
          "motion.divisor = 1",
          c.output.rate_hz, task_rate_hz, c.divisor));
    }
    hal::MotionSenderConfig sc;
    sc.frame = c.output.kind == "frame";
    sc.frame_format = c.output.frame_format;
    sc.host = c.output.host;
    sc.port = c.output.port;
    sc.rate_hz = c.output.rate_hz;
    sc.task_rate_hz = task_rate_hz;
    sc.min_length_m = c.params.geometry.min_length_m;
    sc.max_length_m = c.params.geometry.max_length_m;
    sc.pose_range_m = c.output.pose_range_m;
    sc.pose_range_rad = c.output.pose_range_rad;
    if (std::string e = sender_.open(sc); !e.empty()) {
      throw std::runtime_error(fmt::format("motion output to {}:{}: {}", sc.host, sc.port, e));
    }
    report_.link_open = true;
  }

  void step(const rt::TickContext& ctx) noexcept override {
    run(false, sim_.setup_.rig_links ? rt::monotonic_now() : ctx.release_time_ns);
  }

  // One drive step: the newest vehicle state (if any), the operator command,
  // the output frame. `quit` asks for a soft park and Off.
  const motion::MotionOutput& run(bool quit, std::int64_t now_ns) noexcept {
    SimState s;
    const std::uint64_t n = sim_.state_.read(s);
    motion::MotionInput& in = in_;
    in.fresh_state = n != 0 && n != last_publication_ && !quit;
    if (in.fresh_state) {
      last_publication_ = n;
      in.vehicle.body.q_world_body = Quat(s.q_wb[0], s.q_wb[1], s.q_wb[2], s.q_wb[3]);
      in.vehicle.body.omega_body_radps = Vec3(s.omega_body_radps[0], s.omega_body_radps[1], s.omega_body_radps[2]);
      in.vehicle.accel_body_mps2 = Vec3(s.accel_body_mps2[0], s.accel_body_mps2[1], s.accel_body_mps2[2]);
      in.vehicle.alpha_body_radps2 = Vec3(s.alpha_body_radps2[0], s.alpha_body_radps2[1], s.alpha_body_radps2[2]);
    }
    in.command.power = true;
    in.command.engage = cfg_.engage_at_start && !quit;
    in.command.quit = quit;
    const motion::SafetyState before = drive_.output().state;
    const motion::MotionOutput& o = drive_.step(in, period_s_);

    hal::MotionSample ms;
    ms.output_enabled = o.output_enabled;
    ms.state = static_cast<std::uint8_t>(o.state);
    ms.length_m = o.length_m;
    ms.pose = o.pose.as_array();
    if (report_.link_open) sender_.step(ms, now_ns);

    MotionReport& r = report_;
    ++r.steps;
    r.state = o.state;
    r.park_reason = o.park_reason;
    r.status = o.status;
    r.frames_sent = sender_.sent();
    r.send_errors = sender_.send_errors();
    const double t_s = static_cast<double>(r.steps) * period_s_;
    if (in.fresh_state) r.last_fresh_s = t_s;
    else ++r.stale_steps;
    if (before != motion::SafetyState::kParking && o.state == motion::SafetyState::kParking &&
        o.park_reason == motion::ParkReason::kWatchdog) {
      ++r.watchdog_parks;
      r.watchdog_park_s = t_s;
    }
    if (o.shaper_limited) ++r.limited_steps;
    if (o.state == motion::SafetyState::kEngaged) r.engaged_s += period_s_;
    for (std::size_t i = 0; i < 6; ++i) {
      r.max_speed_mps = std::max(r.max_speed_mps, std::abs(o.velocity_mps[i]));
      r.max_accel_mps2 = std::max(r.max_accel_mps2, std::abs(o.accel_mps2[i]));
    }
    r.length_m = o.length_m;
    r.pose = ms.pose;
    sim_.motion_report_.publish(r);
    return o;
  }

  std::uint32_t divisor() const noexcept { return divisor_; }
  double period_s() const noexcept { return period_s_; }

 private:
  Simulation& sim_;
  config::MotionConfig cfg_;
  motion::MotionSystem drive_;
  hal::MotionSender sender_;
  motion::MotionInput in_{};
  MotionReport report_{};
  std::uint64_t last_publication_ = 0;
  std::uint32_t divisor_;
  double period_s_;
};

// ----------------------------------------------------------------- loading
class Simulation::Loading final : public rt::Task {
 public:
  Loading(Simulation& sim, const config::LoadingConfig& c, double tick_s)
      : sim_(sim),
        cfg_(c),
        divisor_(divisor_for(c.link.rate_hz, tick_s)),
        source_(travel(c), static_cast<std::int64_t>(std::llround(c.link.timeout_s * 1e9))),
        // The loader reports at least every 20 ms (docs/control-loading.md).
        hub_(hal::LoaderInceptorSource::rig_spec(20.0, 50.0, 500.0)),
        centre_(sim.pilot_trim_.stick) {
    if (!sim.setup_.rig_links) return;
    if (std::string e = source_.open(c.link.host, c.link.port); !e.empty()) {
      throw std::runtime_error(fmt::format("control loader at {}:{}: {}", c.link.host, c.link.port, e));
    }
    report_.link_open = true;
  }

  // The task rate nearest the configured link rate that stays in 50..400 Hz.
  static std::uint32_t divisor_for(double rate_hz, double tick_s) noexcept {
    const double tick_hz = 1.0 / tick_s;
    auto d = static_cast<std::uint32_t>(std::max(1L, std::lround(tick_hz / rate_hz)));
    while (d > 1 && tick_hz / d < 50.0) --d;
    while (tick_hz / d > 400.0) ++d;
    return d;
  }

  void step(const rt::TickContext& ctx) noexcept override {
    const std::int64_t now = sim_.setup_.rig_links ? rt::monotonic_now() : ctx.release_time_ns;
    AfcsOut ao;
    sim_.afcs_out_.read(ao);
    SimState s;
    s.pilot_stick = sim_.pilot_trim_.stick;
    sim_.state_.read(s);
    // The spring centre. With back-driven sticks: the AFCS parallel trim
    // (which follows the stick while the force-trim release is held). With
    // spring-centred ones (additive trim): while the automatic pilot flies,
    // its stick plus the trim (the loader shows what it does); while a human
    // flies (the loader's or the rig's sticks fly the aircraft), the stick's
    // own centre, the trim position of the start, moved to the stick while
    // the cyclic's force-trim release is held.
    const bool backdriven = sim_.setup_.afcs.backdriven_sticks;
    const bool human = sim_.human_flies(s);
    hal::InceptorSample pilot_in;
    const bool release = human && sim_.read_inceptors(pilot_in) && pilot_in.buttons_state == hal::ChannelState::kValid &&
                         pilot_in.pressed(hal::Button::kTrimRelease);
    hal::LoaderCommand cmd;
    std::array<double, hal::kLoaderAxes> centre_norm{};
    for (std::size_t i = 0; i < hal::kLoaderAxes; ++i) {
      if (release && i < 2) centre_[i] = s.pilot_stick[i];
      const double trim_norm = backdriven ? ao.trim[i] : (human ? centre_[i] : s.pilot_stick[i] + ao.trim[i]);
      centre_norm[i] = trim_norm;
      const loading::AxisParams& a = cfg_.params.axes[i];
      hal::LoaderAxisCommand& ax = cmd.axis[i];
      report_.trim_command_m[i] = source_.to_metres(i, trim_norm);
      ax.trim_m = static_cast<float>(report_.trim_command_m[i]);
      ax.gradient_N_per_m = static_cast<float>(a.gradient_N_per_m);
      ax.breakout_N = static_cast<float>(a.breakout_N);
      ax.friction_N = static_cast<float>(a.friction_N);
      ax.damping_Ns_per_m = static_cast<float>(a.damping_Ns_per_m);
    }
    LoadingReport& r = report_;
    if (r.link_open) {
      if (source_.link().send(cmd, now)) ++r.commands_sent;
      else ++r.send_errors;
    }
    hal::SourceOutput out;
    hub_.set_connected(0, r.link_open, now);  // a link that is open but silent goes stale
    source_.poll(out, now);
    hub_.merge(0, out, now);
    hub_.update(now);
    // An axis flies only once the loader has brought its stick to the spring
    // centre (within 2% of its travel): until then it reads as waiting, so
    // the aircraft keeps its trim while the loader moves from where it was.
    hal::InceptorSample sample = hub_.sample();
    for (std::size_t i = 0; i < hal::kLoaderAxes; ++i) {
      hal::AxisChannel& ch = sample.axes[i];
      if (!aligned_[i] && ch.state == hal::ChannelState::kValid) {
        const auto axis = static_cast<hal::Axis>(i);
        const double travel = hal::axis_max(axis) - hal::axis_min(axis);
        aligned_[i] = std::abs(static_cast<double>(ch.value) - centre_norm[i]) <= 0.02 * travel;
      }
      if (!aligned_[i] && ch.state != hal::ChannelState::kNoSource) ch.state = hal::ChannelState::kWaiting;
    }
    sim_.loader_inceptor_.publish(sample);

    ++r.steps;
    r.reports = source_.reports();
    const hal::LoaderInceptorSample& l = source_.last();
    r.link_fresh = !l.stale;
    r.loader_status = l.loader_status;
    std::uint64_t stale = 0;
    for (std::size_t i = 0; i < hal::kAxisCount; ++i) stale += hub_.counters().stale[i];
    r.stale_transitions = stale;
    for (std::size_t i = 0; i < hal::kLoaderAxes; ++i) {
      r.position_m[i] = l.position_m[i];
      r.reported_trim_m[i] = l.trim_m[i];
    }
    sim_.loading_report_.publish(r);
  }

  std::uint32_t divisor() const noexcept { return divisor_; }

 private:
  static std::array<hal::LoaderTravel, hal::kLoaderAxes> travel(const config::LoadingConfig& c) noexcept {
    std::array<hal::LoaderTravel, hal::kLoaderAxes> t{};
    for (std::size_t i = 0; i < hal::kLoaderAxes; ++i) t[i] = {c.params.axes[i].min_m, c.params.axes[i].max_m};
    return t;
  }

  Simulation& sim_;
  config::LoadingConfig cfg_;
  std::uint32_t divisor_;
  hal::LoaderInceptorSource source_;
  hal::InceptorHub hub_;
  LoadingReport report_{};
  std::array<double, hal::kLoaderAxes> centre_{};  // spring centre of the sticks (additive trim, human flying)
  std::array<bool, hal::kLoaderAxes> aligned_{};   // the loader has reached the spring centre once
};

// -------------------------------------------------------------- simulation
void Simulation::RigTaskDeleter::operator()(Motion* m) const noexcept { delete m; }
void Simulation::RigTaskDeleter::operator()(Loading* l) const noexcept { delete l; }

void Simulation::make_rig_tasks() {
  if (setup_.motion) motion_.reset(new Motion(*this, *setup_.motion, setup_.dt_s));
  if (setup_.loading) {
    loading_.reset(new Loading(*this, *setup_.loading, setup_.dt_s));
    // After the rig's devices; the loader is a pilot's hand on a stick.
    loader_device_ = static_cast<std::uint8_t>(std::min<std::size_t>(setup_.inceptor_sources, 31));
    setup_.human_sources |= 1U << loader_device_;
  }
}

bool Simulation::read_inceptors(hal::InceptorSample& is) const noexcept {
  bool have = setup_.inceptors != nullptr && setup_.inceptors->read(is) != 0;
  if (loading_) {
    hal::InceptorSample loader;
    if (loader_inceptor_.read(loader) != 0) {
      hal::fill_missing(is, loader, loader_device_);
      have = true;
    }
  }
  return have;
}

void Simulation::append_rig_tasks(std::vector<rt::TaskSpec>& table) const {
  const auto add = [&](std::size_t i, std::uint32_t divisor) {
    rt::TaskSpec spec = kRigTasks[i];
    spec.divisor = divisor;
    if (spec.offset >= spec.divisor) spec.offset = 0;
    table.push_back(spec);
  };
  if (motion_) add(kMotionSpec, motion_->divisor());
  if (loading_) add(kLoadingSpec, loading_->divisor());
}

void Simulation::append_rig_tasks(std::vector<rt::Task*>& list) {
  if (motion_) list.push_back(motion_.get());
  if (loading_) list.push_back(loading_.get());
}

const rt::Latest<MotionReport>* Simulation::motion_report() const noexcept { return motion_ ? &motion_report_ : nullptr; }
const rt::Latest<LoadingReport>* Simulation::loading_report() const noexcept { return loading_ ? &loading_report_ : nullptr; }
const rt::Latest<hal::InceptorSample>* Simulation::loader_inceptor() const noexcept {
  return loading_ ? &loader_inceptor_ : nullptr;
}

motion::SafetyState Simulation::park_motion(double max_wait_s) {
  if (!motion_) return motion::SafetyState::kOff;
  MotionReport r;
  motion_report_.read(r);
  if (!setup_.rig_links) return r.state;
  const auto period_ns = static_cast<std::int64_t>(std::llround(motion_->period_s() * 1e9));
  std::int64_t next = rt::monotonic_now();
  const std::int64_t deadline = next + static_cast<std::int64_t>(max_wait_s * 1e9);
  for (;;) {
    next += period_ns;
    sleep_until_ns(next);
    const motion::MotionOutput& o = motion_->run(true, rt::monotonic_now());
    if (o.state == motion::SafetyState::kOff || o.state == motion::SafetyState::kFault) return o.state;
    if (rt::monotonic_now() >= deadline) return o.state;
  }
}

}  // namespace hsim::tasks
