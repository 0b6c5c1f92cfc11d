// Packet capture of the visual link on loopback: tcpdump (Debian package
// tcpdump) records the datagrams VisualLink sends to three image-generator
// ports, and the captured UDP payloads are decoded and compared with the
// frames that were sent (the sender's own log). Skipped, with the reason,
// only when tcpdump is missing or cannot open the loopback interface.
#include <gtest/gtest.h>

#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <bit>
#include <cstdlib>
#include <chrono>
#include <cstring>
#include <fstream>
#include <iterator>
#include <map>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "hal/visual/visual_codec.hpp"
#include "hal/visual/visual_link.hpp"
#include "udp_receiver.hpp"

extern char** environ;

namespace {

using namespace hsim::hal;
using hsim::test::UdpReceiver;

std::string find_tool(const char* name) {
  for (const char* dir : {"/usr/bin/", "/usr/sbin/", "/bin/", "/sbin/"}) {
    const std::string p = std::string(dir) + name;
    if (::access(p.c_str(), X_OK) == 0) return p;
  }
  return "";
}

std::string slurp(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), {});
}

struct Datagram {
  std::uint16_t dst_port = 0;
  std::vector<std::byte> payload;
};

std::uint32_t rd32(const std::string& s, std::size_t o, bool swap) {
  std::uint32_t v;
  std::memcpy(&v, s.data() + o, 4);
  return swap ? __builtin_bswap32(v) : v;
}
std::uint16_t be16(const unsigned char* p) { return static_cast<std::uint16_t>((p[0] << 8) | p[1]); }

// Minimal pcap reader (the libpcap file format: 24-byte global header,
// 16-byte record headers) for IPv4/UDP over the link types tcpdump uses on
// "lo": Ethernet (1), Linux cooked v1 (113) and v2 (276).
std::vector<Datagram> read_pcap(const std::string& path, std::string& why) {
  const std::string s = slurp(path);
  std::vector<Datagram> out;
  if (s.size() < 24) {
    why = "capture file too short";
    return out;
  }
  std::uint32_t magic;
  std::memcpy(&magic, s.data(), 4);
  const bool swap = magic == 0xd4c3b2a1u || magic == 0x4d3cb2a1u;
  if (!swap && magic != 0xa1b2c3d4u && magic != 0xa1b23c4du) {
    why = "not a pcap file";
    return out;
  }
  const std::uint32_t link = rd32(s, 20, swap);
  std::size_t l2 = 0;
  if (link == 1)
    l2 = 14;
  else if (link == 113)
    l2 = 16;
  else if (link == 276)
    l2 = 20;
  else {
    why = "unsupported link type " + std::to_string(link);
    return out;
  }
  for (std::size_t o = 24; o + 16 <= s.size();) {
    const std::uint32_t incl = rd32(s, o + 8, swap);
    const auto* p = reinterpret_cast<const unsigned char*>(s.data() + o + 16);
    o += 16 + incl;
    if (o > s.size() || incl < l2 + 28) continue;
    const unsigned char* ip = p + l2;
    if ((ip[0] >> 4) != 4 || ip[9] != 17) continue;  // IPv4, UDP
    const std::size_t ihl = static_cast<std::size_t>(ip[0] & 0xf) * 4;
    const unsigned char* udp = ip + ihl;
    const std::size_t udp_len = be16(udp + 4);
    if (l2 + ihl + udp_len > incl || udp_len < 8) continue;
    Datagram d;
    d.dst_port = be16(udp + 2);
    d.payload.resize(udp_len - 8);
    std::memcpy(d.payload.data(), udp + 8, udp_len - 8);
    out.push_back(std::move(d));
  }
  return out;
}

double le_f64(const std::vector<std::byte>& b, std::size_t o) {
  std::uint64_t v = 0;
  for (int i = 7; i >= 0; --i) v = (v << 8) | static_cast<std::uint64_t>(b[o + static_cast<std::size_t>(i)]);
  return std::bit_cast<double>(v);
}

VisualFrame frame_n(std::uint64_t n) {
  VisualFrame f;
  f.seq = n;
  f.tick = 6 * n;
  f.sim_time_s = 0.015592 * static_cast<double>(n);
  f.inceptor_seq = 1000 + n;
  f.heli.latitude_rad = 0.874 + 1e-7 * static_cast<double>(n);
  f.heli.longitude_rad = -0.0881 - 2e-7 * static_cast<double>(n);
  f.heli.altitude_m = 25.0 - 0.01 * static_cast<double>(n);
  f.heli.yaw_rad = 0.3;
  f.heli.rotor_azimuth_rad = 0.342 * static_cast<double>(n);
  f.heli.blade_count = 5;
  f.heli.blade_flap_rad[2] = 0.001 * static_cast<double>(n);
  f.ship.latitude_rad = 0.8741;
  f.ship.longitude_rad = -0.0880;
  f.hud.radar_height_m = 17.0 - 0.01 * static_cast<double>(n);
  f.hud.landing_cue = LandingCue::kCaution;
  return f;
}

TEST(VisualCapture, CapturedPayloadsDecodeToTheFramesSent) {
  const std::string tcpdump = find_tool("tcpdump");
  if (tcpdump.empty())
    GTEST_SKIP() << "tcpdump is not installed (Debian package tcpdump; scripts/dev deps installs it)";

  UdpReceiver hs, fg, xp;  // listening, so the kernel sends no ICMP errors
  ASSERT_TRUE(hs.ok() && fg.ok() && xp.ok());
  char dir_template[] = "/tmp/hsim-visual-capture-XXXXXX";
  ASSERT_NE(::mkdtemp(dir_template), nullptr);
  const std::string dir = dir_template;
  const std::string pcap = dir + "/visual.pcap";
  const std::string err = dir + "/tcpdump.err";
  const std::string filter = "udp and (dst port " + std::to_string(hs.port()) + " or dst port " +
                             std::to_string(fg.port()) + " or dst port " + std::to_string(xp.port()) + ")";
  // Per frame: hsim-visual, FGNetFDM, VEHX heli, VEHX ship, 4 DREF values;
  // frame 0 also the 2 X-Plane overrides. tcpdump exits after that many.
  constexpr std::uint64_t kFrames = 50;
  const std::uint64_t expected_packets = kFrames * 8 + 2;
  std::vector<std::string> args = {tcpdump, "-i", "lo",   "-n", "--immediate-mode",
                                   "-U",    "-s", "2048", "-c", std::to_string(expected_packets),
                                   "-w",    pcap};
  if (::geteuid() == 0) args.insert(args.end(), {"-Z", "root"});  // keep write access to the root-owned temp dir
  args.push_back(filter);
  std::vector<char*> argv;
  for (auto& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  posix_spawn_file_actions_t fa;
  posix_spawn_file_actions_init(&fa);
  posix_spawn_file_actions_addopen(&fa, 1, "/dev/null", O_WRONLY, 0);
  posix_spawn_file_actions_addopen(&fa, 2, err.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  pid_t pid = 0;
  ASSERT_EQ(posix_spawn(&pid, tcpdump.c_str(), &fa, nullptr, argv.data(), environ), 0);
  posix_spawn_file_actions_destroy(&fa);

  // tcpdump says "listening on lo" once the capture is open.
  bool listening = false;
  int status = 0;
  for (int i = 0; i < 200 && !listening; ++i) {
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
    listening = slurp(err).find("listening on") != std::string::npos;
    if (!listening && ::waitpid(pid, &status, WNOHANG) == pid) {
      GTEST_SKIP() << "tcpdump cannot capture on lo here: " << slurp(err);
    }
  }
  if (!listening) {
    ::kill(pid, SIGKILL);
    ::waitpid(pid, &status, 0);
    FAIL() << "tcpdump did not start listening within 10 s: " << slurp(err);
  }

  VisualLinkConfig c;
  c.destinations = {{VisualProtocol::kHsimVisual, "127.0.0.1", hs.port()},
                    {VisualProtocol::kFlightGearFdm, "127.0.0.1", fg.port()},
                    {VisualProtocol::kXPlane, "127.0.0.1", xp.port()}};
  c.xplane_ship_index = 1;
  VisualLink link(c);
  std::map<std::uint64_t, std::int64_t> send_time;  // the sender's log: seq -> visual_send_ns
  for (std::uint64_t n = 0; n < kFrames; ++n) {
    const VisualSendResult r = link.send(frame_n(n));
    ASSERT_EQ(r.datagrams_dropped, 0u);
    send_time[n] = r.first_send_begin_ns;
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  }
  // Wait for tcpdump to have written every packet (-c), at most 10 s.
  bool exited = false;
  for (int i = 0; i < 200 && !exited; ++i) {
    exited = ::waitpid(pid, &status, WNOHANG) == pid;
    if (!exited) std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
  if (!exited) {
    ::kill(pid, SIGINT);
    ::waitpid(pid, &status, 0);
  }
  EXPECT_TRUE(exited) << "tcpdump did not see all " << expected_packets << " datagrams: " << slurp(err);

  std::string why;
  const auto captured = read_pcap(pcap, why);
  ASSERT_TRUE(why.empty()) << why;
  std::size_t n_hs = 0, n_fg = 0, n_vehx_heli = 0, n_vehx_ship = 0, n_dref = 0;
  std::map<std::uint64_t, int> seen;
  for (const Datagram& d : captured) {
    if (d.dst_port == hs.port()) {
      VisualFrame got;
      ASSERT_EQ(decode_hsim_visual(d.payload, got), HsimDecodeStatus::kOk);
      ASSERT_LT(got.seq, kFrames);
      ++seen[got.seq];
      // Every field equals what was sent; the send time equals the logged one.
      VisualFrame want = frame_n(got.seq);
      want.t.visual_send_ns = send_time[got.seq];
      std::array<std::byte, kHsimVisualBytes> a{}, b{};
      encode_hsim_visual(want, a);
      encode_hsim_visual(got, b);
      EXPECT_EQ(a, b) << "seq " << got.seq;
      EXPECT_EQ(got.heli.blade_flap_rad[2], 0.001 * static_cast<double>(got.seq));
      EXPECT_EQ(got.hud.landing_cue, LandingCue::kCaution);
      ++n_hs;
    } else if (d.dst_port == fg.port()) {
      ASSERT_EQ(d.payload.size(), kFgNetFdmBytes);
      // FGNetFDM frames arrive in send order; the n-th carries frame n.
      const VisualFrame want = frame_n(n_fg);
      FgNetFdmPose pose;
      ASSERT_TRUE(decode_fgnetfdm_pose(d.payload, pose));  // 408 bytes, version 24
      EXPECT_EQ(pose.longitude_rad, want.heli.longitude_rad);
      EXPECT_EQ(pose.latitude_rad, want.heli.latitude_rad);
      EXPECT_EQ(pose.altitude_m, want.heli.altitude_m);
      EXPECT_EQ(pose.psi_rad, static_cast<float>(want.heli.yaw_rad));
      EXPECT_EQ(pose.agl_m, static_cast<float>(want.hud.radar_height_m));
      std::array<std::byte, kFgNetFdmBytes> a{};
      encode_fgnetfdm(want, a);
      EXPECT_TRUE(std::equal(a.begin(), a.end(), d.payload.begin()));
      ++n_fg;
    } else if (d.dst_port == xp.port()) {
      if (d.payload.size() == kXPlaneVehxBytes) {
        ASSERT_EQ(std::memcmp(d.payload.data(), "VEHX\0", 5), 0);
        const auto index = static_cast<unsigned>(d.payload[5]);
        if (index == 0) {
          const VisualFrame want = frame_n(n_vehx_heli);
          EXPECT_NEAR(le_f64(d.payload, 9), want.heli.latitude_rad * 180.0 / 3.141592653589793, 1e-12);
          EXPECT_EQ(le_f64(d.payload, 25), want.heli.altitude_m);
          ++n_vehx_heli;
        } else {
          EXPECT_EQ(index, 1u);
          ++n_vehx_ship;
        }
      } else if (d.payload.size() == kXPlaneDrefBytes) {
        EXPECT_EQ(std::memcmp(d.payload.data(), "DREF\0", 5), 0);
        ++n_dref;
      }
    }
  }
  EXPECT_EQ(n_hs, kFrames);
  EXPECT_EQ(seen.size(), kFrames);
  EXPECT_EQ(n_fg, kFrames);
  EXPECT_EQ(n_vehx_heli, kFrames);
  EXPECT_EQ(n_vehx_ship, kFrames);
  EXPECT_EQ(n_dref, kFrames * 4 + 2);  // 4 values per frame + 2 overrides on frame 0 (period 64)

  // The same capture through tools/visual/hsim-visual-dump --pcap (its own
  // Python reading of docs/hsim-visual.md and of the pcap format).
  if (::access("/usr/bin/python3", X_OK) == 0) {
    const std::string json = dir + "/dump.json";
    const std::string cmd = "/usr/bin/python3 " + std::string(HSIM_SOURCE_DIR) +
                            "/tools/visual/hsim-visual-dump --pcap " + pcap + " --port " + std::to_string(hs.port()) +
                            " --json > " + json + " 2>/dev/null";
    EXPECT_EQ(std::system(cmd.c_str()), 0);
    std::istringstream lines(slurp(json));
    std::string l;
    std::uint64_t n = 0;
    while (std::getline(lines, l)) {
      EXPECT_NE(l.find("\"seq\": " + std::to_string(n) + ","), std::string::npos) << l.substr(0, 80);
      EXPECT_NE(l.find("\"visual_send_ns\": " + std::to_string(send_time[n]) + ","), std::string::npos);
      ++n;
    }
    EXPECT_EQ(n, kFrames);
    std::remove(json.c_str());
  }
  std::remove(pcap.c_str());
  std::remove(err.c_str());
  ::rmdir(dir.c_str());
}

}  // namespace
