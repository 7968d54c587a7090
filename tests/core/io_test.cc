// Readers and writers of the contract formats: round trips are exact, errors name the place.
#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <limits>

#include "dtg/error.h"
#include "dtg/measurements.h"
#include "dtg/passport.h"
#include "dtg/plan.h"
#include "dtg/stand_geometry.h"
#include "dtg/text_number.h"
#include "dtg/units.h"
#include "support/test_support.h"

namespace dtg {
namespace {

std::string ErrorOf(const std::function<void()>& f) {
  try {
    f();
  } catch (const Error& e) {
    EXPECT_EQ(e.kind(), ErrorKind::kBadInput);
    return e.what();
  }
  ADD_FAILURE() << "no error";
  return "";
}

TEST(TextNumber, StrictFiniteNumbers) {
  EXPECT_EQ(ParseFiniteDouble(" 1.5e-3 "), 1.5e-3);
  EXPECT_EQ(ParseFiniteDouble("-0"), 0.0);
  for (const char* bad : {"", "nan", "inf", "-inf", "1.5x", "0x10", "1,5", "1e999"})
    EXPECT_FALSE(ParseFiniteDouble(bad).has_value()) << bad;
  for (double v : {74.932, 0.1 + 0.2, 1e-300, -123456789.123456789})
    EXPECT_EQ(std::strtod(FormatDouble(v).c_str(), nullptr), v);
  EXPECT_EQ(FormatDouble(74.932), "74.932");
}

// Subnormals are finite numbers (issue 29: "1e-310" was refused, strtod's ERANGE on underflow
// taken for overflow). The smallest subnormal is 2^-1074; below half of it a decimal rounds to 0.
TEST(TextNumber, SubnormalsAreFiniteNumbers) {
  EXPECT_EQ(ParseFiniteDouble("4.9e-324"), std::ldexp(1.0, -1074));
  EXPECT_EQ(ParseFiniteDouble("-4.9e-324"), -std::ldexp(1.0, -1074));
  const std::optional<double> v = ParseFiniteDouble("1e-310");
  ASSERT_TRUE(v.has_value());
  EXPECT_GT(*v, 0.0);
  EXPECT_LT(*v, std::numeric_limits<double>::min());  // subnormal indeed
  EXPECT_NEAR(*v / 1e-310, 1.0, 1e-9);
  EXPECT_EQ(ParseFiniteDouble("2.2250738585072014e-308"), std::numeric_limits<double>::min());
  EXPECT_EQ(ParseFiniteDouble("1e-400"), 0.0);
  EXPECT_EQ(ParseFiniteDouble("1.7976931348623157e308"), std::numeric_limits<double>::max());
  for (const char* bad : {"1e309", "-1e309", "1.8e308"})
    EXPECT_FALSE(ParseFiniteDouble(bad).has_value()) << bad;
  // And so the measurements reader takes them.
  const MeasurementSet m = ParseMeasurementsCsv(
      "start,position,theta_deg,phi_deg,Jx_mA,Jy_mA\ns1,1A,0,0,1e-310,4.9e-324\n", "sub.csv");
  ASSERT_EQ(m.rows.size(), 1u);
  EXPECT_EQ(m.rows[0].J_mA(1), std::ldexp(1.0, -1074));
  EXPECT_NEAR(m.rows[0].J_mA(0) / 1e-310, 1.0, 1e-9);
}

// Quoted input is an excerpt (issue 29: a 2 MB field made a 2,000,102-byte message): 80 bytes
// at most, cut at a character boundary, "..." at the end.
TEST(ErrorExcerpt, LongInputIsCutWithAnEllipsis) {
  EXPECT_EQ(Excerpt("1.5x"), "1.5x");
  EXPECT_EQ(Excerpt(std::string(80, 'a')), std::string(80, 'a'));
  EXPECT_EQ(Excerpt(std::string(81, 'a')), std::string(77, 'a') + "...");
  // "\u00e9" is two bytes: a cut between them backs up to the character before.
  std::string accents;
  for (int i = 0; i < 60; ++i) accents += "\u00e9";
  const std::string e = Excerpt(accents);
  EXPECT_EQ(e, accents.substr(0, 76) + "...");
}

TEST(ErrorExcerpt, MeasurementsFieldOfTwoMegabytes) {
  const std::string field(2'000'000, '7');
  try {
    ParseMeasurementsCsv(
        "start,position,theta_deg,phi_deg,Jx_mA,Jy_mA\ns1,1A,0,0," + field + "x,0\n", "big.csv");
    FAIL() << "accepted";
  } catch (const Error& e) {
    EXPECT_EQ(e.id(), "csv.number");
    const std::string what = e.what();
    EXPECT_LT(what.size(), 200u) << what.size();
    EXPECT_NE(what.find("big.csv:2:"), std::string::npos) << what;
    EXPECT_NE(what.find("Jx_mA = '" + std::string(77, '7') + "...' is not a finite number"),
              std::string::npos)
        << what;
  }
}

// The backstop for text quoted without Excerpt: every line at most 1 KiB plus the marker, head
// and tail kept, field references whole, other lines untouched.
TEST(ErrorExcerpt, EveryMessageLineIsBounded) {
  const std::string long_line = "start " + std::string(5000, 'x') + " end";
  const Error e(ErrorKind::kBadInput, "t.id",
                "first line\n" + long_line + "\nlast " + RequestField("lat_deg"));
  const std::string what = e.what();
  EXPECT_LT(what.size(), 1200u);
  EXPECT_EQ(what.substr(0, 17), "first line\nstart ");
  EXPECT_NE(what.find(" bytes left out) ... "), std::string::npos) << what;
  EXPECT_NE(what.find("x end\nlast lat_deg"), std::string::npos) << what;
  // A reference straddling the cut is left out whole, never split.
  const std::string around =
      std::string(500, 'a') + RequestField("consistency_alpha") + std::string(3000, 'b');
  const std::string t = Error(ErrorKind::kBadInput, "t.id", around).message_template();
  EXPECT_EQ(t.substr(0, 506), std::string(500, 'a') + " ... (") << t.substr(0, 600);
}

// what() carries the id, as the CLI ends its line (issue 27, item 6: a C++ caller logging what()
// had no id to look up); the front ends' own wordings (Render) do not repeat it.
TEST(ErrorWhat, EndsWithTheId) {
  const Error e(ErrorKind::kBadInput, "request.lat_deg",
                RequestField("lat_deg") + "=200 is outside [-90, 90] deg");
  EXPECT_STREQ(e.what(), "lat_deg=200 is outside [-90, 90] deg [request.lat_deg]");
  EXPECT_EQ(e.Render(NeutralField), "lat_deg=200 is outside [-90, 90] deg");
  EXPECT_EQ(e.Render([](const FieldRef& r) { return "--" + r.field; }),
            "--lat_deg=200 is outside [-90, 90] deg");
  try {
    ThrowBadInput("csv.open", "m.csv: cannot open");
  } catch (const std::exception& any) {  // as a caller that knows nothing of dtg::Error sees it
    EXPECT_STREQ(any.what(), "m.csv: cannot open [csv.open]");
  }
}

// Numbers in messages in their shortest form (issue 29: std::to_string printed 1e152 in 160
// fixed-point digits).
TEST(ErrorNumbers, HugeAnglesInShortestForm) {
  try {
    XiIndexOfTheta(1e152);  // a multiple of 45 in double, outside +-165
    FAIL() << "accepted";
  } catch (const Error& e) {
    EXPECT_EQ(e.id(), "plan.theta-range");
    EXPECT_EQ(std::string(e.what()).rfind("theta_deg = 1e+152 deg lies outside", 0), 0u)
        << e.what();
  }
  try {
    XiIndexOfTheta(22.5);
    FAIL() << "accepted";
  } catch (const Error& e) {
    EXPECT_EQ(std::string(e.what()).rfind("theta_deg = 22.5 deg is not a multiple", 0), 0u)
        << e.what();
  }
}

TEST(MeasurementsCsv, ColumnOrderFreeCommentsAndUnknownColumnsKept) {
  const MeasurementSet s = ParseMeasurementsCsv(
      "# comment\n"
      "Jy_mA,note,position,start,phi_deg,theta_deg,Jx_mA,gyro,base_azimuth_deg,samples\n"
      "\n"
      "0.2, hello ,1A,s1,0,0,0.1,SN7,10.75,6000\n"
      "  # indented comment\n"
      "0.4,\"a, quoted\",1B,s1,90,0,0.3,SN7,10.75,6000\n",
      "m.csv");
  ASSERT_EQ(s.rows.size(), 2u);
  EXPECT_EQ(s.rows[1].position, "1B");
  EXPECT_EQ(s.rows[1].gyro, "SN7");
  EXPECT_DOUBLE_EQ(s.rows[1].J_mA(0), 0.3);
  EXPECT_DOUBLE_EQ(s.rows[1].J_mA(1), 0.4);
  EXPECT_DOUBLE_EQ(s.rows[0].base_azimuth_deg, 10.75);
  EXPECT_EQ(*s.rows[0].samples, 6000);
  EXPECT_EQ(s.rows[1].line, 6);
  EXPECT_FALSE(s.rows[0].sigma_J_mA.has_value());
}

TEST(MeasurementsCsv, RoundTripIsExact) {
  MeasurementSet s;
  s.source = "mem";
  MeasurementRow r;
  r.gyro = "a,b";  // needs quoting
  r.start = "s1";
  r.position = "1A";
  r.theta_deg = 0;
  r.phi_deg = 270;
  r.base_azimuth_deg = -10.75;
  r.J_mA = {0.1 + 0.2, -1.0 / 3.0};
  r.sigma_J_mA = Eigen::Vector2d(1e-4, 2.5e-4);
  r.samples = 6000;
  r.duration_s = 60.0;
  s.rows.push_back(r);
  const MeasurementSet back = ParseMeasurementsCsv(FormatMeasurementsCsv(s, "two\nlines"), "x");
  ASSERT_EQ(back.rows.size(), 1u);
  EXPECT_EQ(back.rows[0].gyro, "a,b");
  EXPECT_EQ(back.rows[0].J_mA, r.J_mA);
  EXPECT_EQ(*back.rows[0].sigma_J_mA, *r.sigma_J_mA);
  EXPECT_EQ(back.rows[0].base_azimuth_deg, -10.75);
  EXPECT_EQ(*back.rows[0].samples, 6000);
  EXPECT_EQ(*back.rows[0].duration_s, 60.0);
}

TEST(MeasurementsCsv, CrossRowRules) {
  const std::string h = "start,position,theta_deg,phi_deg,Jx_mA,Jy_mA\n";
  EXPECT_NE(ErrorOf([&] {
              ParseMeasurementsCsv(h + "s1,1A,0,0,1,2\ns2,1A,90,0,1,2\n", "m.csv");
            }).find("m.csv:3: position '1A'"),
            std::string::npos);
  // The same label at the same angles in two starts is fine (a second run).
  EXPECT_EQ(ParseMeasurementsCsv(h + "s1,1A,0,0,1,2\ns2,1A,0,0,1,2\n", "m.csv").rows.size(), 2u);
}

TEST(Passport, RoundTripAndMissingPositionsIdeal) {
  StandPassport p;
  p.stand = "SN-001";
  p.positions["1A"].angles_rad = {0.001, -0.002, 10.75 * kDegToRad};
  p.positions["1A"].sigma_rad[2] = 0.001 * kDegToRad;
  test::ScratchDir dir;
  WritePassportJson(dir.File("p.json"), p);
  const StandPassport back = ReadPassportJson(dir.File("p.json"));
  EXPECT_EQ(back.stand, "SN-001");
  for (int k = 0; k < 3; ++k)
    EXPECT_NEAR(back.positions.at("1A").angles_rad[k], p.positions["1A"].angles_rad[k], 1e-17);
  EXPECT_FALSE(back.positions.at("1A").sigma_rad[0].has_value());
  EXPECT_NEAR(*back.positions.at("1A").sigma_rad[2], 0.001 * kDegToRad, 1e-18);
  EXPECT_EQ(back.AnglesRad("2B"), (std::array<double, 3>{0, 0, 0}));
}

TEST(Plan, SeedPlanShipped) {
  const TestPlan plan =
      ReadTestPlanYaml(std::string(DTG_SOURCE_DIR) + "/data/plans/eight-position.yaml");
  ASSERT_EQ(plan.starts.size(), 2u);
  EXPECT_EQ(plan.PositionCount(), 8);
  EXPECT_EQ(plan.starts[1].positions[3].label, "2D");
  EXPECT_DOUBLE_EQ(plan.starts[1].positions[3].theta_deg, 90);
  EXPECT_DOUBLE_EQ(plan.starts[1].positions[3].phi_deg, 270);
  EXPECT_DOUBLE_EQ(plan.MeasuringTime_s(), 8 * (60.0 + 30.0));
  EXPECT_DOUBLE_EQ(plan.sample_rate_hz, 100.0);
}

TEST(Plan, AzimuthsAndRepeatsExpand) {
  const TestPlan plan =
      ReadTestPlanYaml(std::string(DTG_SOURCE_DIR) + "/data/plans/four-azimuths.yaml");
  ASSERT_EQ(plan.starts.size(), 8u);
  EXPECT_EQ(plan.starts[2].id, "s1_az90");
  EXPECT_DOUBLE_EQ(plan.starts[7].base_azimuth_deg, 270);
}

TEST(Plan, ErrorsNameLineAndColumn) {
  const std::string head = "format: dtg-test-plan/1\nstarts:\n  - id: s1\n    positions:\n";
  EXPECT_NE(ErrorOf([&] {
              ParseTestPlanYaml(head +
                                    "      - {label: 1A, theta_deg: 0, phi_deg: 0}\n"
                                    "      - {label: 2A, theta_deg: 90, phi_deg: 0}\n",
                                "p.yaml");
            }).find("p.yaml:6:9: theta changes inside start 's1'"),
            std::string::npos);
  EXPECT_NE(ErrorOf([&] {
              ParseTestPlanYaml(head + "      - {label: 1A, theta_deg: x, phi_deg: 0}\n", "p.yaml");
            }).find("p.yaml:5:"),
            std::string::npos);
  EXPECT_NE(ErrorOf([&] {
              ParseTestPlanYaml(head + "      - {label: 1A, theta_deg: 0, phi: 0}\n", "p.yaml");
            }).find("unknown key 'phi'"),
            std::string::npos);
  EXPECT_NE(ErrorOf([&] {
              ParseTestPlanYaml("format: dtg-test-plan/1\nstarts: [\n", "p.yaml");
            }).find("p.yaml:"),
            std::string::npos);
  EXPECT_NE(ErrorOf([&] { ParseTestPlanYaml("", "p.yaml"); }).find("empty"), std::string::npos);
  EXPECT_NE(ErrorOf([&] {
              ParseTestPlanYaml("format: dtg-test-plan/1\ndwell_s: -1\n" + head.substr(24) +
                                    "      - {label: 1A, theta_deg: 0, phi_deg: 0}\n",
                                "p.yaml");
            }).find("dwell_s = -1 is outside"),
            std::string::npos);
  // repeats above its limit says the limit, not only the lower bound, at the key's line.
  const std::string one = head.substr(24) + "      - {label: 1A, theta_deg: 0, phi_deg: 0}\n";
  EXPECT_NE(ErrorOf([&] {
              ParseTestPlanYaml("format: dtg-test-plan/1\nrepeats: 10001\n" + one, "p.yaml");
            }).find("p.yaml:2:10: repeats must be a whole number in [1, 10000]"),
            std::string::npos);
  EXPECT_EQ(
      ParseTestPlanYaml("format: dtg-test-plan/1\nrepeats: 10000\n" + one, "p.yaml").starts.size(),
      10000u);  // the limit itself is allowed
}

}  // namespace
}  // namespace dtg
