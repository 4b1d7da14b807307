// The one validator of the user's parameters: the same ranges and messages for the command line
// (with "--"), the session and the command socket.
#include "engine/api/params.h"

#include <gtest/gtest.h>

#include <cmath>

#include "engine/api/commands.h"

namespace pushbench {
namespace {

TEST(Params, RangesSayTheirBoundsUnitAndWhatZeroMeans) {
  EXPECT_EQ(range_problem(param::kK, 5), "");
  EXPECT_EQ(range_problem(param::kK, 1), "");
  EXPECT_EQ(range_problem(param::kK, 15), "");
  EXPECT_EQ(range_problem(param::kK, 16), "k: must be in [1, 15]");
  EXPECT_EQ(range_problem(param::kK, 0, "--"), "--k: must be in [1, 15]");
  // An open lower bound: 0 is out, anything above it in.
  EXPECT_EQ(range_problem(param::kKw, 0.0), "kw: must be in (0, 0.5] m");
  EXPECT_EQ(range_problem(param::kKw, 1e-9), "");
  EXPECT_EQ(range_problem(param::kKw, 0.5), "");
  EXPECT_EQ(range_problem(param::kOffset, 0.0), "");
  EXPECT_EQ(range_problem(param::kOffset, -0.01, "--"),
            "--offset: must be in [0, 0.5] m (0 = the 90th percentile of the strategy's |s|)");
  EXPECT_EQ(range_problem(param::kSamples, 1000001), "samples: must be in [1, 1000000]");
  EXPECT_EQ(range_problem(param::kSpeed, 0.05),
            "speed: must be in [0.1, 1000] simulated s per wall s");
  EXPECT_EQ(range_problem(param::kTimeLimit, 86401, "--"), "--time-limit: must be in (0, 86400] s");
  // NaN is outside every range.
  EXPECT_NE(range_problem(param::kOffset, std::nan("")), "");
  EXPECT_NE(range_problem(param::kTimeLimit, std::nan("")), "");
}

TEST(Params, DeliveryOptionsNameTheirFirstFieldOutOfRange) {
  EXPECT_EQ(options_problem({}), "");
  EXPECT_EQ(options_problem({5, 0.6, 0.0, 480.0}, "--"), "--kw: must be in (0, 0.5] m");
  EXPECT_EQ(options_problem({0, 0.6, 0.0, 480.0}), "k: must be in [1, 15]");
  EXPECT_EQ(options_problem({5, 0.018, 0.0, 0.0}), "time-limit: must be in (0, 86400] s");
}

TEST(Params, GoalTolerancesAreCheckedAndACoverageNeedsAHeading) {
  EXPECT_TRUE(GoalTolerance{}.paper());
  EXPECT_EQ(tolerance_problem({}, false), "");
  EXPECT_EQ(tolerance_problem({0.005, 1.5, 0.95}, true), "");
  EXPECT_EQ(tolerance_problem({-0.01, 10.0, {}}, false, "--"),
            "--tolerance: must be in (0, 1] m (the position's)");
  EXPECT_EQ(tolerance_problem({0.01, std::nan(""), {}}, false, "--"),
            "--tolerance: must be in (0, 180] degrees (the heading's)");
  EXPECT_EQ(tolerance_problem({0.022, 10.0, 0.0}, true), "coverage: must be in (0, 1]");
  EXPECT_EQ(tolerance_problem({0.022, 10.0, 1.01}, true), "coverage: must be in (0, 1]");
  EXPECT_EQ(tolerance_problem({0.022, 10.0, std::nan("")}, true), "coverage: must be in (0, 1]");
  EXPECT_EQ(tolerance_problem({0.022, 10.0, 1.0}, true), "");
  EXPECT_EQ(tolerance_problem({0.022, 10.0, 0.95}, false, "--")
                .rfind("--coverage: needs a goal "
                       "heading",
                       0),
            0u);
  // The command says which field.
  Command c;
  c.kind = Command::Kind::kDeliver;
  c.tolerance.coverage = 0.95;
  EXPECT_EQ(validate(c).field, "coverage");
  c.goal_heading = 0.3;
  EXPECT_TRUE(validate(c).ok());
  c.tolerance.position = 0.0;
  EXPECT_EQ(validate(c).field, "tolerance");
}

TEST(Params, ACommandIsCheckedAgainstTheSameRangesAndNamesTheField) {
  Command p;
  p.kind = Command::Kind::kParams;
  EXPECT_TRUE(validate(p).ok());  // nothing given: nothing changes
  p.kw = 0.7;
  Reply r = validate(p);
  EXPECT_EQ(r.code, Reply::Code::kBadInput);
  EXPECT_EQ(r.field, "kw");
  EXPECT_EQ(r.error, range_problem(param::kKw, 0.7));
  p.kw.reset();
  p.speed = 2000;
  EXPECT_EQ(validate(p).field, "speed");
  Command c;
  c.kind = Command::Kind::kCollect;
  c.samples = 0;
  EXPECT_EQ(validate(c).error, "samples: must be in [1, 1000000]");
  c.samples = 400;
  EXPECT_TRUE(validate(c).ok());
  Command d;
  d.kind = Command::Kind::kDeliver;
  d.method = "teleport";
  EXPECT_EQ(validate(d).field, "method");
  d.method = "dipole";
  d.goal_heading = 1.0;
  EXPECT_EQ(validate(d).field, "theta");  // the dipole delivers a position only
  d.method = "planned";
  EXPECT_TRUE(validate(d).ok());
  d.method = "auto";  // the default, as the CLI's
  EXPECT_TRUE(validate(d).ok());
  EXPECT_EQ(Command{}.method, "auto");
}

}  // namespace
}  // namespace pushbench
