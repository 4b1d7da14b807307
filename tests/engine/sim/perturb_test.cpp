#include "engine/sim/perturb.h"

#include <gtest/gtest.h>

#include "engine/sim/support.h"
#include "tests/test_util.h"

namespace pushbench {
namespace {

TEST(Perturb, ParsesKeysAndRefusesBadParts) {
  const Perturbation p = parse_perturbation("ground=0.7,contact=2,com=0.02@45");
  EXPECT_DOUBLE_EQ(p.ground, 0.7);
  EXPECT_DOUBLE_EQ(p.contact, 2.0);
  EXPECT_DOUBLE_EQ(p.com_shift, 0.02);
  ASSERT_TRUE(p.com_angle.has_value());
  EXPECT_NEAR(*p.com_angle, kPi / 4, 1e-12);
  EXPECT_FALSE(parse_perturbation("com=0.01").com_angle.has_value());
  for (const char* bad : {"", "ground", "ground=x", "ground=0", "ground=nan", "contact=1,contact=2",
                          "mass=2", "com=0.5", "com=-0.01", "com=0.02@north"}) {
    EXPECT_THROW(parse_perturbation(bad), InputError) << bad;
  }
  try {
    parse_perturbation("ground=1,spin=3", "--perturb");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("--perturb: unknown key 'spin'"), std::string::npos)
        << e.what();
  }
}

TEST(Perturb, ScalesFrictionAndMovesTheCentreOfMassByTheShiftKeepingTheMass) {
  const ObjectDef box = test::object("box");
  std::string what;
  const ObjectDef f = perturbed_object(box, parse_perturbation("ground=1.4,contact=0.5"), 1, &what);
  EXPECT_DOUBLE_EQ(f.ground_friction, box.ground_friction * 1.4);
  EXPECT_DOUBLE_EQ(f.contact_friction, box.contact_friction * 0.5);
  EXPECT_EQ(f.mass_distribution.size(), box.mass_distribution.size());
  EXPECT_NE(what.find("ground friction"), std::string::npos) << what;
  for (const char* name : {"box", "L-shape", "scissors"}) {
    const ObjectDef o = test::object(name);
    const ObjectDef m = perturbed_object(o, parse_perturbation("com=0.02@0"), 1, &what);
    EXPECT_EQ(m.ground_friction, o.ground_friction) << name;
    EXPECT_EQ(m.mass, o.mass) << name;
    // Checked with a finer quadrature than the bisection used.
    const Vec2 c0 = make_footprint(o, 600, 24).com_B, c1 = make_footprint(m, 600, 24).com_B;
    EXPECT_NEAR(c1.x - c0.x, 0.02, 0.0008) << name << ": " << what;
    EXPECT_NEAR(c1.y - c0.y, 0.0, 0.0008) << name;
    EXPECT_NEAR(make_footprint(m).mass, o.mass, 1e-9) << name;
  }
  // No direction given: drawn from the seed, the same for the same seed.
  const Perturbation p = parse_perturbation("com=0.015");
  const Vec2 a = make_footprint(perturbed_object(box, p, 3)).com_B;
  const Vec2 b = make_footprint(perturbed_object(box, p, 3)).com_B;
  const Vec2 c = make_footprint(perturbed_object(box, p, 4)).com_B;
  EXPECT_EQ(a, b);
  EXPECT_GT(norm(a - c), 0.005);
}

TEST(Perturb, AShiftTheOutlineHasNoRoomForIsBadInput) {
  const ObjectDef disk = test::object("disk");
  EXPECT_THROW(perturbed_object(disk, parse_perturbation("com=0.1@0"), 1), InputError);
}

}  // namespace
}  // namespace pushbench
