// tools/visual/hsim-visual-dump decodes hsim-visual with its own (Python,
// struct-module) reading of docs/hsim-visual.md. This checks the document,
// the C++ encoder and the tool against each other: frames sent by VisualLink
// come out of the tool's --json with the values sent.
#include <gtest/gtest.h>

#include <fcntl.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "hal/visual/visual_link.hpp"
#include "udp_receiver.hpp"

extern char** environ;

namespace {

using namespace hsim::hal;

TEST(VisualDumpTool, DecodesWhatTheLinkSends) {
  if (::access("/usr/bin/python3", X_OK) != 0) GTEST_SKIP() << "python3 is not installed";
  const std::uint16_t port = hsim::test::closed_port();
  const std::string tool = std::string(HSIM_SOURCE_DIR) + "/tools/visual/hsim-visual-dump";
  char out_template[] = "/tmp/hsim-visual-dump-XXXXXX";
  const int out_fd = ::mkstemp(out_template);
  ASSERT_GE(out_fd, 0);
  ::close(out_fd);
  std::vector<std::string> args = {"/usr/bin/python3", tool, "--host", "127.0.0.1",   "--port", std::to_string(port),
                                   "--count",          "5",  "--json", "--timeout-s", "10"};
  std::vector<char*> argv;
  for (auto& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  posix_spawn_file_actions_t fa;
  posix_spawn_file_actions_init(&fa);
  posix_spawn_file_actions_addopen(&fa, 1, out_template, O_WRONLY | O_TRUNC, 0);
  posix_spawn_file_actions_addopen(&fa, 2, "/dev/null", O_WRONLY, 0);
  pid_t pid = 0;
  ASSERT_EQ(posix_spawn(&pid, argv[0], &fa, nullptr, argv.data(), environ), 0);
  posix_spawn_file_actions_destroy(&fa);

  VisualLinkConfig c;
  c.destinations = {{VisualProtocol::kHsimVisual, "127.0.0.1", port}};
  VisualLink link(c);
  int status = 0;
  bool exited = false;
  // Frames sent before the tool has bound its port are refused; keep sending.
  for (std::uint64_t n = 0; n < 1000 && !exited; ++n) {
    VisualFrame f;
    f.seq = n;
    f.tick = 6 * n;
    f.sim_time_s = 0.0156 * static_cast<double>(n);
    f.heli.altitude_m = 100.0 + static_cast<double>(n);
    f.heli.blade_flap_rad[7] = 0.5;
    f.ship.spot_velocity_ned_mps = {1.0, 2.0, 3.0};
    f.hud.landing_cue = LandingCue::kNoGo;
    f.hud.bearing_to_spot_rad = 2.5;
    link.send(f);
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
    exited = ::waitpid(pid, &status, WNOHANG) == pid;
  }
  if (!exited) {
    ::kill(pid, SIGKILL);
    ::waitpid(pid, &status, 0);
  }
  ASSERT_TRUE(exited && WIFEXITED(status) && WEXITSTATUS(status) == 0);
  std::ifstream in(out_template);
  std::string line;
  int lines = 0;
  while (std::getline(in, line)) {
    const auto j = nlohmann::json::parse(line);
    const auto seq = j.at("seq").get<std::uint64_t>();
    EXPECT_EQ(j.at("tick").get<std::uint64_t>(), 6 * seq);
    EXPECT_EQ(j.at("heli_altitude_m").get<double>(), 100.0 + static_cast<double>(seq));
    EXPECT_EQ(j.at("blade_flap_rad").at(7).get<double>(), 0.5);
    EXPECT_EQ(j.at("spot_velocity_ned_mps").at(2).get<double>(), 3.0);
    EXPECT_EQ(j.at("landing_cue_name").get<std::string>(), "no-go");
    EXPECT_EQ(j.at("bearing_to_spot_rad").get<double>(), 2.5);
    EXPECT_GT(j.at("visual_send_ns").get<std::int64_t>(), 0);
    ++lines;
  }
  EXPECT_EQ(lines, 5);
  std::remove(out_template);
}

}  // namespace
