// The instructor's command protocol (app/ios/command_protocol.hpp) as units:
// every command's JSON to its typed form, each refusal naming the field, its
// unit and range, and a command back to the fields the event log shows.
#include <gtest/gtest.h>

#include <cmath>
#include <variant>

#include "ios/command_protocol.hpp"

namespace hsim::app {
namespace {

namespace cmd = tasks::cmd;

IosRequest parsed(const char* json, int engines = 3) {
  IosRequest r;
  const std::string err = parse_ios_command(nlohmann::json::parse(json), engines, r);
  EXPECT_EQ(err, "") << json;
  return r;
}

std::string refused(const char* json, int engines = 3) {
  IosRequest r;
  return parse_ios_command(nlohmann::json::parse(json), engines, r);
}

TEST(IosProtocol, EachCommandBecomesItsType) {
  EXPECT_TRUE(std::holds_alternative<cmd::Freeze>(parsed(R"({"command":"freeze"})").command.what));
  EXPECT_TRUE(std::holds_alternative<cmd::Run>(parsed(R"({"command":"run"})").command.what));
  const auto w = std::get<cmd::Wind>(parsed(R"({"command":"wind","from_deg":270,"speed_kt":25})").command.what);
  EXPECT_EQ(w.from_deg, 270.0);
  EXPECT_EQ(w.speed_kt, 25.0);
  const auto sh = std::get<cmd::Ship>(parsed(R"({"command":"ship","speed_kt":14,"heading_deg":10})").command.what);
  EXPECT_EQ(sh.speed_kt, 14.0);
  EXPECT_EQ(sh.heading_deg, 10.0);
  EXPECT_FALSE(std::get<cmd::Autopilot>(parsed(R"({"command":"autopilot","engaged":false})").command.what).engaged);
  const auto a = std::get<cmd::Afcs>(parsed(R"({"command":"afcs","attitude":true})").command.what);
  EXPECT_EQ(a.modes, tasks::kAfcsSas | tasks::kAfcsAttitude) << "SAS on unless said, the holds off unless said";
  const auto e = std::get<cmd::Fail>(parsed(R"({"command":"failure","failure":"engine","engine":2})").command.what);
  EXPECT_EQ(e.which, tasks::Failure::kEngine);
  EXPECT_TRUE(e.active);
  EXPECT_EQ(e.index, 2);
  const auto ax = std::get<cmd::Fail>(
      parsed(R"({"command":"failure","failure":"inceptor","axis":"collective","active":false})").command.what);
  EXPECT_EQ(ax.which, tasks::Failure::kInceptor);
  EXPECT_FALSE(ax.active);
  EXPECT_EQ(ax.index, 2);
}

TEST(IosProtocol, AResetAndARepositionAreRestartsWithWhatToTrim) {
  const IosRequest reset = parsed(R"({"command":"reset"})");
  EXPECT_TRUE(std::holds_alternative<cmd::Restart>(reset.command.what));
  EXPECT_TRUE(reset.restart.to_start);
  const IosRequest move = parsed(R"({"command":"reposition","x_m":-200,"y_m":30,"height_m":15})");
  EXPECT_FALSE(move.restart.to_start);
  EXPECT_EQ(move.restart.rel_x_m, -200.0);
  EXPECT_EQ(move.restart.rel_y_m, 30.0);
  EXPECT_EQ(move.restart.height_m, 15.0);
}

TEST(IosProtocol, ASeaStateIsBalesHsAndTpAndTheDirectionIsLeftForTheService) {
  const auto s = std::get<cmd::Sea>(parsed(R"({"command":"sea","sea_state":6})").command.what);
  EXPECT_NEAR(s.hs_m, 5.0, 1e-9);  // Bales (1983), North Atlantic, sea state 6
  EXPECT_NEAR(s.tp_s, 12.4, 1e-9);
  EXPECT_TRUE(std::isnan(s.toward_deg)) << "unchanged: the service fills in the sea's direction now";
  EXPECT_EQ(s.fade_s, kSeaFadeS);
  const auto g =
      std::get<cmd::Sea>(parsed(R"({"command":"sea","hs_m":2,"tp_s":8,"from_deg":90,"fade_s":20})").command.what);
  EXPECT_EQ(g.toward_deg, 90.0) << "where the waves come from, as given (the service turns it round)";
  EXPECT_EQ(g.fade_s, 20.0);
}

TEST(IosProtocol, ARefusalNamesTheFieldItsUnitAndItsRange) {
  EXPECT_EQ(refused(R"([1,2])"), "the body must be a JSON object such as {\"command\": \"freeze\"}");
  EXPECT_EQ(refused(R"({"x":1})"), "'command' (a string) is missing");
  EXPECT_NE(refused(R"({"command":"jump"})").find("unknown command 'jump'"), std::string::npos);
  EXPECT_NE(refused(R"({"command":"wind","from_deg":400,"speed_kt":10})").find("'from_deg' = 400 is outside [0, 360]"),
            std::string::npos);
  EXPECT_NE(refused(R"({"command":"wind","from_deg":"east","speed_kt":10})").find("'from_deg' must be a number"),
            std::string::npos);
  EXPECT_NE(refused(R"({"command":"wind","from_deg":10})").find("'speed_kt' is missing (kt in [0, 80])"),
            std::string::npos);
  EXPECT_NE(refused(R"({"command":"failure","failure":"engine","engine":4})", 3).find("'engine' = 4 is outside [1, 3]"),
            std::string::npos);
  EXPECT_EQ(refused(R"({"command":"failure","failure":"engine","engine":1.5})"), "'engine' must be a whole number");
  EXPECT_NE(refused(R"({"command":"failure","failure":"rotor"})").find("unknown failure 'rotor'"), std::string::npos);
  EXPECT_NE(refused(R"({"command":"afcs","hover":true})").find("unknown AFCS mode 'hover'"), std::string::npos);
  EXPECT_EQ(refused(R"({"command":"sea","sea_state":5,"hs_m":3})"),
            "give either 'sea_state' or 'hs_m' and 'tp_s', not both");
  EXPECT_EQ(refused(R"({"command":"autopilot"})"), "'engaged' (true or false) is missing");
}

TEST(IosProtocol, ACommandsFieldsAreWhatTheEventLogShows) {
  tasks::IosCommand c;
  c.what = cmd::Fail{tasks::Failure::kInceptor, true, 3};
  EXPECT_EQ(command_fields(c, nullptr),
            (nlohmann::json{{"failure", "inceptor"}, {"active", true}, {"axis", "pedals"}}));
  c.what = cmd::Afcs{tasks::kAfcsSas | tasks::kAfcsHeading};
  EXPECT_EQ(command_fields(c, nullptr), (nlohmann::json{{"modes", {"sas", "heading"}}}));
  c.what = cmd::Sea{5.0, 12.4, 30.0, 60.0};
  const nlohmann::json s = command_fields(c, nullptr);
  EXPECT_EQ(s["sea_state"], 6);
  EXPECT_EQ(s["from_deg"], 210.0) << "waves toward 030 come from 210";
  c.what = cmd::Restart{};
  tasks::Restart r;
  r.rel_x_m = -100.0;
  r.rel_y_m = 5.0;
  r.height_m = 12.0;
  EXPECT_EQ(command_fields(c, &r), (nlohmann::json{{"x_m", -100.0}, {"y_m", 5.0}, {"height_m", 12.0}}));
  EXPECT_EQ(command_fields(c, nullptr), nlohmann::json::object());
}

}  // namespace
}  // namespace hsim::app
