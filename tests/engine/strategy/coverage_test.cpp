#include "engine/strategy/coverage.h"

#include <gtest/gtest.h>

namespace pushbench {
namespace {

/// A push from the stance at `stance_deg` round the marker, `at_deg` off the line to it.
PushSample push_from(double stance_deg, double at_deg, double moved_deg = 0.0) {
  PushSample s;
  s.p = unit(deg2rad(stance_deg)) * 0.15;
  s.r = unit(deg2rad(stance_deg + 180.0 + at_deg)) * 0.04;
  s.s = unit(deg2rad(moved_deg)) * 0.03;
  return s;
}

TEST(Coverage, BinsStanceDirectionAndMotionInTheMarkerFrame) {
  const Coverage c;  // 12 stances of 30 deg (bin 0 centred on 0), 3 directions over +-60 deg
  EXPECT_EQ(c.contact_bin(unit(deg2rad(0.0))), 0);
  EXPECT_EQ(c.contact_bin(unit(deg2rad(14.0))), 0);
  EXPECT_EQ(c.contact_bin(unit(deg2rad(16.0))), 1);
  EXPECT_EQ(c.contact_bin(unit(deg2rad(90.0))), 3);
  EXPECT_EQ(c.contact_bin(unit(deg2rad(-16.0))), 11);
  EXPECT_EQ(c.contact_bin(unit(deg2rad(180.0))), 6);
  // Straight at the marker is the middle direction; to the right (clockwise) the first.
  const PushSample at = push_from(90.0, 0.0), right = push_from(90.0, -45.0),
                   left = push_from(90.0, 45.0), wide = push_from(90.0, 100.0);
  EXPECT_EQ(c.direction_bin(at.p, at.r), 1);
  EXPECT_EQ(c.direction_bin(right.p, right.r), 0);
  EXPECT_EQ(c.direction_bin(left.p, left.r), 2);
  EXPECT_EQ(c.direction_bin(wide.p, wide.r), 2);  // clamped into the last bin
  EXPECT_EQ(c.motion_bin(unit(deg2rad(-90.0))), 9);
  EXPECT_NEAR(rad2deg(c.contact_centre(3)), 90.0, 1e-9);
  EXPECT_NEAR(rad2deg(c.direction_centre(0)), -40.0, 0.2);
}

TEST(Coverage, CountsFilledShareAndExtremes) {
  std::vector<PushSample> v;
  EXPECT_EQ(coverage_of(v).control_filled(), 0.0);
  for (int k = 0; k < 12; ++k)
    for (double a : {-40.0, 0.0, 40.0}) v.push_back(push_from(30.0 * k, a, 30.0 * k + 180.0));
  Coverage full = coverage_of(v);
  EXPECT_EQ(full.samples, 36);
  EXPECT_DOUBLE_EQ(full.control_filled(), 1.0);
  EXPECT_DOUBLE_EQ(full.motion_filled(), 1.0);
  EXPECT_EQ(full.control_min(), 1);
  EXPECT_EQ(full.control_max(), 1);
  // The object moves away from the stance: stance 0 -> motion 180.
  EXPECT_EQ(full.contact_motion[0 * 12 + 6], 3);
  full.add(push_from(0.0, 0.0, 180.0));
  EXPECT_EQ(full.control_max(), 2);
  EXPECT_NE(full.summary().find("36 of 36"), std::string::npos) << full.summary();
  // One stance only: a twelfth of the stances, a third of its directions empty or not.
  const Coverage one = coverage_of({push_from(60.0, 0.0), push_from(60.0, 40.0)});
  EXPECT_NEAR(one.control_filled(), 2.0 / 36.0, 1e-12);
  EXPECT_EQ(one.control_min(), 0);
  EXPECT_NEAR(one.motion_filled(), 1.0 / 12.0, 1e-12);
  EXPECT_NE(one.text_map().find("60 |"), std::string::npos) << one.text_map();
}

}  // namespace
}  // namespace pushbench
