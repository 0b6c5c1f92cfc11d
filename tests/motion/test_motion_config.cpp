// Rig-file sections [motion] and [loading]: the example file reads, validates
// and equals the built-in defaults where it says so; errors name file, line, key.
#include <gtest/gtest.h>

#include "config/motion_config.hpp"
#include "config/rig_config.hpp"
#include "config/toml_reader.hpp"
#include "hal/motion/motion_frame.hpp"

using namespace hsim::config;

TEST(MotionConfig, ExampleRigFileReadsAndMatchesDefaults) {
  Document doc(std::string(HSIM_SOURCE_DIR) + "/config/rig/motion_example.toml");
  const MotionConfig m = read_motion(doc.root().section("motion"));
  const LoadingConfig l = read_loading(doc.root().section("loading"));
  EXPECT_NO_THROW(doc.finish());  // every key in the example is known
  const hsim::motion::MotionParams d = hsim::motion::default_motion_params();
  for (std::size_t i = 0; i < 6; ++i) {
    EXPECT_NEAR((m.params.geometry.base_joint_m[i] - d.geometry.base_joint_m[i]).norm(), 0.0, 1e-12);
    EXPECT_NEAR((m.params.geometry.platform_joint_m[i] - d.geometry.platform_joint_m[i]).norm(), 0.0, 1e-12);
    EXPECT_NEAR(m.params.washout.pose_limit[i], d.washout.pose_limit[i], 1e-12);
  }
  EXPECT_NEAR(m.params.geometry.min_length_m, d.geometry.min_length_m, 1e-12);
  EXPECT_NEAR(m.params.washout.tilt.max_rate_radps, d.washout.tilt.max_rate_radps, 1e-12);
  EXPECT_NEAR(m.params.washout.rotation[1].limit_radps, d.washout.rotation[1].limit_radps, 1e-12);
  EXPECT_EQ(m.params.washout.translation[0].order, 3);
  EXPECT_EQ(m.output.kind, "frame");
  std::string err;
  EXPECT_TRUE(hsim::hal::parse_frame_format(m.output.frame_format, err)) << err;
  EXPECT_EQ(l.params.axes[2].detent_count, 1u);
  EXPECT_EQ(l.params.axes[0].gradient_N_per_m, 263.0);
  EXPECT_EQ(l.link.rate_hz, 200.0);
}

TEST(MotionConfig, ExplicitActuatorGeometry) {
  std::string text = "[motion.geometry]\nneutral_height_m = 0.55\nmin_length_m = 0.575\nmax_length_m = 0.825\n";
  const auto g = hsim::motion::default_motion_params().geometry;
  for (std::size_t i = 0; i < 6; ++i) {
    text += "[[motion.geometry.actuator]]\n";
    text += "base_joint_m = [" + std::to_string(g.base_joint_m[i].x()) + ", " + std::to_string(g.base_joint_m[i].y()) +
            ", 0.0]\n";
    text += "platform_joint_m = [" + std::to_string(g.platform_joint_m[i].x()) + ", " +
            std::to_string(g.platform_joint_m[i].y()) + ", 0.0]\n";
  }
  Document doc = Document::from_string(text, "rig.toml");
  const MotionConfig m = read_motion(doc.root().section("motion"));
  EXPECT_NO_THROW(doc.finish());
  EXPECT_NEAR(m.params.geometry.base_joint_m[3].x(), g.base_joint_m[3].x(), 1e-6);
}

TEST(MotionConfig, ErrorsNameFileLineAndKey) {
  auto error_of = [](const std::string& text, bool loading) -> std::string {
    try {
      Document doc = Document::from_string(text, "rig.toml");
      if (loading)
        read_loading(doc.root().section("loading"));
      else
        read_motion(doc.root().section("motion"));
      doc.finish();
    } catch (const ConfigError& e) {
      return e.what();
    }
    return "";
  };
  EXPECT_EQ(error_of("[motion.washout.x]\norder = 4\n", false),
            "rig.toml:2: motion.washout.x.order: must be in [2, 3] (got 4)");
  EXPECT_EQ(error_of("[motion.limits]\nmax_speed_mps = -1\n", false),
            "rig.toml:2: motion.limits.max_speed_mps: must be > 0 (got -1)");
  EXPECT_EQ(error_of("[motion.washout.tilt]\nmax_rate_deg = 3\n", false)
                .rfind("rig.toml:2: motion.washout.tilt.max_rate_deg: unknown key", 0),
            0u);
  EXPECT_EQ(error_of("[loading.link]\nrate_hz = 1000\n", true),
            "rig.toml:2: loading.link.rate_hz: must be in [50, 400] (got 1000)");
  // Geometry whose neutral pose is outside the stroke.
  EXPECT_NE(error_of("[motion.geometry]\nstroke_m = 0.012\n", false).find("stroke too short"), std::string::npos);
  // The links' rule (hal/udp_peer_rule.hpp): bound to loopback by default, so a platform or a
  // loader on another machine needs this machine's address on its network.
  EXPECT_EQ(error_of("[motion.output]\nhost = \"192.168.1.20\"\n", false)
                .rfind("rig.toml:2: motion.output.host: the peer 192.168.1.20 is not on this machine", 0),
            0u)
      << error_of("[motion.output]\nhost = \"192.168.1.20\"\n", false);
  EXPECT_EQ(error_of("[loading.link]\nhost = \"10.0.0.7\"\nbind_address = \"127.0.0.1\"\n", true)
                .rfind("rig.toml:3: loading.link.bind_address: the peer 10.0.0.7 is not on this machine", 0),
            0u);
  EXPECT_EQ(error_of("[loading.link]\nhost = \"loader.local\"\n", true),
            "rig.toml:2: loading.link.host: must be a numeric IPv4 address (got \"loader.local\")");
  EXPECT_EQ(error_of("[loading.link]\nhost = \"10.0.0.7\"\nbind_address = \"10.0.0.1\"\n", true), "");
  EXPECT_EQ(error_of("[motion.output]\nhost = \"10.0.0.8\"\nbind_address = \"0.0.0.0\"\n", false), "");
}

TEST(RigFile, MotionAndLoadingAreOffUnlessTheRigFileHasThem) {
  // The default rig drives no platform and no loader: `hsim run` works on a
  // machine without rigs.
  const RigFile d = load_rig_file(default_rig_path());
  EXPECT_FALSE(d.motion);
  EXPECT_FALSE(d.loading);
  EXPECT_EQ(d.inceptors.devices.size(), 2u);
  // The example has both, with the task settings' defaults.
  const RigFile e = load_rig_file(std::string(HSIM_SOURCE_DIR) + "/config/rig/motion_example.toml");
  ASSERT_TRUE(e.motion);
  ASSERT_TRUE(e.loading);
  EXPECT_EQ(e.motion->divisor, 2u);
  EXPECT_TRUE(e.motion->engage_at_start);
  EXPECT_EQ(e.loading->link.port, 5123);
  // The rig-sim rig: the default inceptors, HSMO to rig-sim's default port.
  const RigFile r = load_rig_file(std::string(HSIM_SOURCE_DIR) + "/config/rig/rig-sim.toml");
  ASSERT_TRUE(r.motion);
  ASSERT_TRUE(r.loading);
  EXPECT_EQ(r.motion->output.kind, "hsmo");
  EXPECT_EQ(r.motion->output.port, 4123);
  EXPECT_EQ(r.inceptors.devices.size(), d.inceptors.devices.size());
  // A section switched off is validated but absent; inceptors and drives share one file.
  const RigFile off = load_rig_file_from_string(
      "[[device]]\nname = \"hands-off\"\nkind = \"scripted\"\n"
      "[motion]\nenabled = false\ndivisor = 1\n[loading]\nenabled = false\n",
      "off.toml");
  EXPECT_FALSE(off.motion);
  EXPECT_FALSE(off.loading);
  EXPECT_EQ(off.inceptors.devices.size(), 1u);
  // Errors name file, line and key; the motion divisor keeps the drive >= 60 Hz.
  try {
    load_rig_file_from_string("[motion]\ndivisor = 7\n", "bad.toml");
    FAIL() << "divisor 7 accepted";
  } catch (const ConfigError& err) {
    EXPECT_NE(std::string(err.what()).find("bad.toml:2"), std::string::npos) << err.what();
    EXPECT_NE(std::string(err.what()).find("motion.divisor"), std::string::npos) << err.what();
  }
  EXPECT_THROW(load_rig_file_from_string("[motion]\nenabeld = true\n", "typo.toml"), ConfigError);
}
