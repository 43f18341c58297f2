#include "sil/fault_plan.hpp"

#include <gtest/gtest.h>

#include <stdexcept>
#include <string>

namespace aerie::sil {
namespace {

TEST(FaultPlan, ParsesEveryKindWithAndWithoutArguments) {
  const Fault gs = parse_fault("gs-killed@300");
  EXPECT_EQ(gs.kind, FaultKind::kGsKilled);
  EXPECT_DOUBLE_EQ(gs.at_s, 300);
  const Fault mav = parse_fault("mav-lost@12.5:2");
  EXPECT_EQ(mav.kind, FaultKind::kMavLost);
  EXPECT_DOUBLE_EQ(mav.at_s, 12.5);
  ASSERT_TRUE(mav.mav_id.has_value());
  EXPECT_EQ(*mav.mav_id, 2);
  EXPECT_FALSE(parse_fault("mav-lost@0").mav_id.has_value());
  EXPECT_EQ(parse_fault("rtk-link-down@1").kind, FaultKind::kRtkLinkDown);
  EXPECT_EQ(parse_fault("corrections-stopped@1").kind, FaultKind::kCorrectionsStopped);
  const Fault loss = parse_fault("packet-loss@60:0.25");
  EXPECT_EQ(loss.kind, FaultKind::kPacketLoss);
  EXPECT_DOUBLE_EQ(loss.loss_probability, 0.25);
  EXPECT_DOUBLE_EQ(parse_fault("packet-loss@60").loss_probability, 0.3);
}

TEST(FaultPlan, SpecsReadBackToTheSameFault) {
  for (const char* spec : {"gs-killed@300", "mav-lost@40:3", "mav-lost@40", "rtk-link-down@0",
                           "corrections-stopped@120.5", "packet-loss@0:0.3", "packet-loss@5:1"}) {
    const Fault f = parse_fault(spec);
    const Fault g = parse_fault(to_spec(f));
    EXPECT_EQ(g.kind, f.kind) << spec;
    EXPECT_EQ(g.at_s, f.at_s) << spec;
    EXPECT_EQ(g.mav_id, f.mav_id) << spec;
    EXPECT_EQ(g.loss_probability, f.loss_probability) << spec;
  }
  EXPECT_EQ(to_spec(parse_fault("mav-lost@40:3")), "mav-lost@40:3");
  EXPECT_EQ(fault_kind_name(FaultKind::kCorrectionsStopped), "corrections-stopped");
}

// Each refusal names the spec and what is wrong with it.
TEST(FaultPlan, RefusesBadSpecsSayingWhy) {
  const auto why = [](const char* spec) {
    try {
      (void)parse_fault(spec);
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string("accepted");
  };
  EXPECT_NE(why("gs-killed").find("expected KIND@T"), std::string::npos);
  const std::string unknown = why("meteor@10");
  EXPECT_NE(unknown.find("unknown kind 'meteor'"), std::string::npos) << unknown;
  EXPECT_NE(unknown.find("packet-loss"), std::string::npos) << unknown;
  for (const char* bad_time :
       {"gs-killed@-1", "gs-killed@nan", "gs-killed@inf", "gs-killed@", "gs-killed@10s"})
    EXPECT_NE(why(bad_time).find("not a finite number"), std::string::npos) << bad_time;
  EXPECT_NE(why("packet-loss@1:1.5").find("not in [0, 1]"), std::string::npos);
  EXPECT_NE(why("packet-loss@1:x").find("not in [0, 1]"), std::string::npos);
  EXPECT_NE(why("mav-lost@1:0").find("not a positive integer"), std::string::npos);
  EXPECT_NE(why("mav-lost@1:1.5").find("not a positive integer"), std::string::npos);
  EXPECT_NE(why("gs-killed@1:2").find("takes no argument"), std::string::npos);
}

}  // namespace
}  // namespace aerie::sil
