#include "rt/realtime.hpp"

#include <fcntl.h>
#include <sched.h>
#include <sys/mman.h>
#include <unistd.h>

#include <cerrno>
#include <cstdint>
#include <cstring>
#include <fstream>

#include <fmt/format.h>

namespace hsim::rt {

bool parse_rt_policy(const std::string& text, RtPolicy& out) noexcept {
  if (text == "off")
    out = RtPolicy::kOff;
  else if (text == "try")
    out = RtPolicy::kTry;
  else if (text == "require")
    out = RtPolicy::kRequire;
  else
    return false;
  return true;
}

DmaLatencyRequest::~DmaLatencyRequest() {
  if (fd_ >= 0) close(fd_);
}

std::string DmaLatencyRequest::acquire() {
  if (fd_ >= 0) return {};
  const int fd = open("/dev/cpu_dma_latency", O_WRONLY | O_CLOEXEC);
  if (fd < 0) return fmt::format("/dev/cpu_dma_latency: {}", std::strerror(errno));
  const std::int32_t zero = 0;
  if (write(fd, &zero, sizeof zero) != static_cast<ssize_t>(sizeof zero)) {
    const int err = errno;
    close(fd);
    return fmt::format("/dev/cpu_dma_latency: write: {}", std::strerror(err));
  }
  fd_ = fd;
  return {};
}

#if defined(__SANITIZE_THREAD__) || defined(__SANITIZE_ADDRESS__)
// The sanitizers reserve terabytes of shadow address space; locking it (and
// every later mapping) fails or exhausts memory, so sanitizer builds never
// lock. They are test builds and say so.
std::string lock_memory() { return "mlockall skipped: sanitizer build (shadow memory cannot be locked)"; }
#else
std::string lock_memory() {
  if (mlockall(MCL_CURRENT | MCL_FUTURE) == 0) return {};
  const int err = errno;
  if (err == ENOMEM || err == EPERM) {
    return fmt::format("mlockall: {} (raise the memlock limit: ulimit -l unlimited, or run as root / CAP_IPC_LOCK)",
                       std::strerror(err));
  }
  return fmt::format("mlockall: {}", std::strerror(err));
}
#endif

void unlock_memory() { munlockall(); }

namespace {
// Each call touches one 16 KiB frame and recurses, so the frames stack up and
// the pages below the current stack pointer become resident.
__attribute__((noinline)) void touch_stack(std::size_t bytes) noexcept {
  constexpr std::size_t kChunk = 16 * 1024;
  volatile unsigned char chunk[kChunk];
  for (std::size_t i = 0; i < kChunk; i += 4096) chunk[i] = 0;
  if (bytes > kChunk) touch_stack(bytes - kChunk);
  chunk[0] = chunk[kChunk - 1];
}
}  // namespace

void prefault_stack(std::size_t bytes) noexcept { touch_stack(bytes); }

int online_cpus() noexcept {
  const long n = sysconf(_SC_NPROCESSORS_ONLN);
  return n > 0 ? static_cast<int>(n) : 1;
}

int last_online_cpu() noexcept {
  cpu_set_t set;
  CPU_ZERO(&set);
  if (sched_getaffinity(0, sizeof set, &set) == 0) {
    for (int c = CPU_SETSIZE - 1; c >= 0; --c) {
      if (CPU_ISSET(c, &set)) return c;
    }
  }
  return online_cpus() - 1;
}

std::string explain_sched_error(int err) {
  if (err == EPERM) {
    std::string why =
        "SCHED_FIFO refused (EPERM): run as root, grant CAP_SYS_NICE, or raise RLIMIT_RTPRIO "
        "(/etc/security/limits.conf: @realtime - rtprio 99)";
    std::ifstream rt("/proc/sys/kernel/sched_rt_runtime_us");
    long runtime = 0;
    if (rt >> runtime && runtime == 0)
      why += "; RT throttling gives real-time tasks no runtime (sched_rt_runtime_us = 0)";
    return why;
  }
  return fmt::format("SCHED_FIFO refused: {}", std::strerror(err));
}

}  // namespace hsim::rt
