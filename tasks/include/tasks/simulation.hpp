#pragma once
// The whole simulation: the helicopter, ship/sea and contact models, the
// AFCS and the automatic pilot, wired as periodic tasks of the executive.
// Data between tasks only through rt::Latest; recording through a ring to a
// writer thread. The composition (files, CLI) lives in app/.
#include <array>
#include <atomic>
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "afcs/afcs.hpp"
#include "config/motion_config.hpp"
#include "config/scenario_config.hpp"
#include "contact/contact_model.hpp"
#include "contact/landing_metrics.hpp"
#include "heli/model.hpp"
#include "hal/inceptor_age.hpp"
#include "hal/inceptor_sample.hpp"
#include "hal/visual_geodesy.hpp"
#include "hal/visual_latency.hpp"
#include "hal/visual_link.hpp"
#include "heli/trim.hpp"
#include "pilot/pilot.hpp"
#include "rt/executive.hpp"
#include "rt/latest.hpp"
#include "ship/deck_monitor.hpp"
#include "ship/sea.hpp"
#include "ship/ship_model.hpp"
#include "tasks/channels.hpp"
#include "tasks/recorder.hpp"
#include "tasks/rig_tasks.hpp"

namespace hsim::tasks {

struct SimSetup {
  config::ScenarioConfig scenario;
  heli::Params aircraft;
  std::vector<contact::LegParams> gear;
  ship::Params ship;
  ship::SeaParams sea;
  afcs::Params afcs;
  afcs::ModeRequest afcs_modes;
  pilot::Params pilot;
  double dt_s = 0.0026;
  // Visual output (rig file [visual]); an empty destination list disables it.
  hal::VisualLinkConfig visual_link;
  hal::VisualOrigin visual_origin;
  // Inceptor samples (the I/O thread's rt::Latest, owned by the caller);
  // null = none. Read once at the start of every dynamics step: they are the
  // pilot's controls when the automatic pilot is off (an axis that never had
  // input stays at the trim position), and their input age is recorded
  // either way. `inceptor_sources` = rig devices (for the age per source).
  const rt::Latest<hal::InceptorSample>* inceptors = nullptr;
  std::size_t inceptor_sources = 0;
  // Taking over from the automatic pilot: while it flies, a human inceptor
  // (rig device i with bit i set in `human_sources`: not a script or a
  // replay) moved by more than `takeover_threshold` of its travel from where
  // it rested, or its AFCS-disengage button, hands the controls to the human
  // for the rest of the run. The difference between the automatic pilot's
  // stick and the human's at that instant fades out linearly over
  // `takeover_fade_s`, so the blades see no step. `takeover_threshold` 0 = never.
  std::uint32_t human_sources = 0;
  double takeover_threshold = 0.10;
  double takeover_fade_s = 1.0;
  std::array<std::uint32_t, 4> divisors{1, 2, 6, 8};  // dynamics, sas, visual, autopilot
  int record_every_ticks = 6;
  // Motion platform and control loader (rig file [motion], [loading]): no
  // task unless set. `rig_links` opens their UDP links; off on the virtual
  // clock, where the tasks run their models but send nothing.
  std::optional<config::MotionConfig> motion;
  std::optional<config::LoadingConfig> loading;
  bool rig_links = false;
};

enum class MissionResult : std::uint8_t { kInProgress, kLanded, kWavedOff, kCrashed, kDitched, kTimedOut };
const char* to_string(MissionResult r) noexcept;

struct MissionStatus {
  MissionResult result = MissionResult::kInProgress;
  bool finished = false;               // the run can stop
  double t_s = 0.0;
  contact::LandingMetrics landing{};
  bool all_wheels_down = false;
  double all_down_time_s = 0.0;
  double time_on_deck_s = 0.0;
  double deck_roll_at_td_deg = 0.0, deck_pitch_at_td_deg = 0.0, deck_heave_rate_at_td_mps = 0.0;
  double rel_vertical_speed_at_td_mps = 0.0, rel_horizontal_speed_at_td_mps = 0.0;
  double position_error_at_td_m = 0.0;
  double max_dist_from_spot_on_deck_m = 0.0;
  // Takeover by a human (SimSetup::human_sources): when and by what (the
  // axis index, hal::Axis, or -1 for the AFCS-disengage button).
  bool taken_over = false;
  double takeover_time_s = 0.0;
  int takeover_axis = -1;
  char reason[96] = {};
  heli::Status heli_status = heli::Status::ok;
};
static_assert(std::is_trivially_copyable_v<MissionStatus>);

// One row of the time history (every `record_every_ticks` dynamics steps).
struct HistoryRow {
  SimState s;
  static const char* csv_header();
  void write_csv(std::FILE* f) const;
};

// One visual frame over the stick-to-display budget, with its breakdown.
struct LatencyViolation {
  std::uint64_t tick = 0;  // of the dynamics step the frame shows
  double t_s = 0.0;        // its sim time
  hal::LatencyFrame frame;
};

class Simulation {
 public:
  // Builds and validates the models, trims the helicopter for the start
  // condition and places it relative to the ship. Throws std::runtime_error
  // (with the reason) if the start cannot be trimmed.
  explicit Simulation(const SimSetup& setup);
  ~Simulation();
  Simulation(const Simulation&) = delete;
  Simulation& operator=(const Simulation&) = delete;

  std::vector<rt::TaskSpec> task_table() const;
  std::vector<rt::Task*> tasks();

  // Lets the dynamics task stop the run when the mission is over.
  void attach(rt::Executive* ex) noexcept { executive_ = ex; }
  // Starts recording the time history into `csv_path` (non-RT writer thread).
  std::string start_recording(const std::string& csv_path) { return recorder_.start(csv_path); }
  void stop_recording() { recorder_.stop(); }
  std::uint64_t recorder_drops() const noexcept { return recorder_.dropped(); }
  std::uint64_t recorder_rows() const noexcept { return recorder_.written(); }

  const rt::Latest<SimState>& state() const noexcept { return state_; }
  MissionStatus mission() const noexcept;
  // Visual output figures (read after the run); null when the visual task is off.
  const hal::LatencyMonitor* visual_latency() const noexcept;
  const hal::VisualLink* visual_link() const noexcept;
  // The first kMaxViolations frames over the budget (the monitor counts all).
  static constexpr std::size_t kMaxViolations = 256;
  std::vector<LatencyViolation> latency_violations() const;
  // Input age at the dynamics task (real clock only): per rig device, the
  // step's read minus the kernel receive time of that device's newest input,
  // every step; and, for the newest input of each new sample, at the first
  // step that reads it. Empty without inceptors.
  std::size_t input_age_sources() const noexcept;
  const hal::InputAgeStats* input_age(std::size_t device) const noexcept;
  const hal::InputAgeStats* input_age_first_read() const noexcept;
  // Simulated time of a CLOCK_MONOTONIC instant of this run (real clock);
  // NaN before the first step or on the virtual clock.
  double sim_time_of(std::int64_t monotonic_ns) const noexcept;
  const heli::TrimResult& trim() const noexcept { return trim_; }
  const SimSetup& setup() const noexcept { return setup_; }
  // Motion and loading tasks (tasks/rig_tasks.hpp); null when not configured.
  const rt::Latest<MotionReport>* motion_report() const noexcept;
  const rt::Latest<LoadingReport>* loading_report() const noexcept;
  // The loader's stick positions as judged by the inceptor hub.
  const rt::Latest<hal::InceptorSample>* loader_inceptor() const noexcept;
  // After the executive has stopped (end of run, Ctrl-C, SIGTERM): runs the
  // motion drive on the real clock with a quit request until the platform is
  // parked and off, sending as in the run, at most `max_wait_s`. Returns the
  // safety state reached. No-op (returns Off) without a motion task.
  motion::SafetyState park_motion(double max_wait_s);
  // Quiescent periods the deck monitor closed during the run (read after it).
  std::vector<ship::QuiescentPeriod> quiescent_periods() const {
    return {periods_.begin(), periods_.begin() + static_cast<std::ptrdiff_t>(period_count_)};
  }

 private:
  class Dynamics;
  class Sas;
  class Autopilot;
  class Visual;
  class Motion;
  class Loading;
  struct RigTaskDeleter {
    void operator()(Motion* m) const noexcept;
    void operator()(Loading* l) const noexcept;
  };
  void make_rig_tasks();
  // The rig's inceptor sample, completed with the control loader's: the
  // loader's stick positions fly the axes the rig has no device for, and its
  // trim-release and beep buttons count with the rig's (hal::fill_missing).
  // False while neither has published.
  bool read_inceptors(hal::InceptorSample& is) const noexcept;
  // A human flies: the automatic pilot is off, or was taken over (as of `s`).
  bool human_flies(const SimState& s) const noexcept { return s.human_in_control || !setup_.scenario.autopilot; }
  void append_rig_tasks(std::vector<rt::TaskSpec>& table) const;
  void append_rig_tasks(std::vector<rt::Task*>& list);

  SimSetup setup_;
  heli::Model heli_;
  heli::TrimResult trim_;
  pilot::Trim pilot_trim_;
  contact::ContactModel contact_;
  std::unique_ptr<ship::ShipModel> ship_;
  rt::Latest<SimState> state_;
  rt::Latest<PilotOut> pilot_out_;
  rt::Latest<AfcsOut> afcs_out_;
  rt::Latest<MissionStatus> mission_;
  rt::Latest<MotionReport> motion_report_;
  rt::Latest<LoadingReport> loading_report_;
  rt::Latest<hal::InceptorSample> loader_inceptor_;
  std::uint8_t loader_device_ = 0xff;  // the loader's device number in the merged sample (a human source)
  Recorder<HistoryRow, 4096> recorder_;
  std::unique_ptr<Dynamics> dynamics_;
  std::unique_ptr<Sas> sas_;
  std::unique_ptr<Autopilot> autopilot_;
  std::unique_ptr<Visual> visual_;
  std::unique_ptr<Motion, RigTaskDeleter> motion_;
  std::unique_ptr<Loading, RigTaskDeleter> loading_;
  rt::Executive* executive_ = nullptr;
  std::atomic<std::int64_t> mono_at_t0_ns_{0};  // CLOCK_MONOTONIC at sim time 0 (real clock), 0 = unknown
  std::array<ship::QuiescentPeriod, 512> periods_{};  // filled on the periodic path: fixed storage
  std::size_t period_count_ = 0;
};

}  // namespace hsim::tasks
