// The plausibility check (dtg/app/plausibility.h) on results written here: which values it
// refuses and which causes it names. The values are the seed's Table 2 gyro
// (data/examples/table2-truth.json) and their images under each mistake as derived in the header
// from seed eq. 2 on the eight-position plan; that the estimator really produces those images
// from mistaken data is tests/cli/plausibility_cli_test.cc's.
#include "dtg/app/plausibility.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "dtg/error.h"

namespace dtg::app {
namespace {

// w_b = W sin(lat) at 55.75 deg, W = 15.0410669 deg/h (docs/physics.md section 6).
const double kWb_deg_h = 15.0410669 * std::sin(55.75 * M_PI / 180.0);

Estimate Est(double value, double sigma = 0.05) {
  Estimate e;
  e.value = value;
  e.sigma = sigma;
  return e;
}

CalibrationResult Table2Result(bool with_site = true) {
  GyroCalibration g;
  g.id = "GVK6-T2";
  const std::pair<const char*, double> values[] = {{"Kx", 74.932},  {"Ky", 74.437}, {"Kxy", 1.502},
                                                   {"Kyx", -1.436}, {"wgx", 2.05},  {"wgy", 2.07},
                                                   {"wkvx", 0.279}, {"wkvy", 0.26}};
  for (const auto& [name, v] : values) g.parameters[name] = Est(v);
  Estimate wh = Est(0.0);
  wh.fitted = false;
  wh.sigma.reset();
  g.parameters["wh"] = wh;
  g.drift_deg_h["s1"] = {Est(-1.101), Est(-0.881)};
  g.drift_deg_h["s2"] = {Est(-1.105), Est(-0.867)};
  CalibrationResult r;
  r.gyros.push_back(g);
  if (with_site) {
    ResultSite site;
    site.latitude_deg = 55.75;
    site.earth_rate_vertical_deg_h = kWb_deg_h;
    r.site = site;
  }
  return r;
}

GyroSpec Spec(bool with_wg_ranges = true) {
  GyroSpec s;
  s.source = "spec.yaml";
  for (const char* k : {"Kx", "Ky"}) s.plausible[k] = {50, 100};
  for (const char* k : {"Kxy", "Kyx", "w0x", "w0y"}) s.plausible[k] = {-10, 10};
  for (const char* k : {"wkvx", "wkvy"}) s.plausible[k] = {-5, 5};
  if (with_wg_ranges)
    for (const char* k : {"wgx", "wgy"}) s.plausible[k] = {-10, 10};
  s.plausible["wh"] = {-0.5, 0.5};
  return s;
}

double& Value(CalibrationResult& r, const char* name) { return r.gyros[0].parameters[name].value; }

std::vector<std::string> Labels(const GyroPlausibility& g) {
  std::vector<std::string> out;
  for (const ImplausibleValue& v : g.values) out.push_back(v.label);
  return out;
}

TEST(Plausibility, ARightResultPassesAndRangesAloneDecide) {
  EXPECT_TRUE(FindImplausible(Table2Result(), Spec()).empty());
  // No ranges: nothing to check, whatever the values.
  CalibrationResult r = Table2Result();
  Value(r, "Kx") = -1e4;
  EXPECT_TRUE(FindImplausible(r, GyroSpec{}).empty());
  EXPECT_NO_THROW(CheckPlausible(r, GyroSpec{}, "spec"));
}

TEST(Plausibility, APolarityNegatesOneColumnOfK) {
  CalibrationResult r = Table2Result();
  Value(r, "Kx") = -74.932;
  Value(r, "Kyx") = 1.436;
  const auto found = FindImplausible(r, Spec());
  ASSERT_EQ(found.size(), 1u);
  EXPECT_EQ(Labels(found[0]), std::vector<std::string>{"Kx"});
  EXPECT_EQ(found[0].causes, std::vector<ImplausibleCause>{ImplausibleCause::kPolarityX});
}

TEST(Plausibility, ASwapOfTheSpinUpPairAlongXAlsoMovesWgx) {
  CalibrationResult r = Table2Result();
  for (const char* k : {"Kx", "Kxy", "wkvx"}) Value(r, k) = -Value(r, k);
  Value(r, "wgx") = 2 * kWb_deg_h - 2.05;  // 22.82
  for (auto& [start, w0] : r.gyros[0].drift_deg_h) w0[0].value = -w0[0].value;
  const auto found = FindImplausible(r, Spec());
  ASSERT_EQ(found.size(), 1u);
  EXPECT_EQ(Labels(found[0]), (std::vector<std::string>{"Kx", "wgx"}));
  EXPECT_EQ(found[0].causes, std::vector<ImplausibleCause>{ImplausibleCause::kSpinUpSwapX});
  // Without a range on wgx, Kx's sign alone cannot tell a polarity from that swap.
  const auto open = FindImplausible(r, Spec(false));
  ASSERT_EQ(open.size(), 1u);
  EXPECT_EQ(open[0].causes, (std::vector<ImplausibleCause>{ImplausibleCause::kPolarityX,
                                                           ImplausibleCause::kSpinUpSwapX}));
}

TEST(Plausibility, TheOtherImagesAreToldApart) {
  {  // 1A <-> 1C
    CalibrationResult r = Table2Result();
    for (const char* k : {"Ky", "Kyx", "wkvy"}) Value(r, k) = -Value(r, k);
    Value(r, "wgy") = 2 * kWb_deg_h - 2.07;
    for (auto& [start, w0] : r.gyros[0].drift_deg_h) w0[1].value = -w0[1].value;
    const auto found = FindImplausible(r, Spec());
    ASSERT_EQ(found.size(), 1u);
    EXPECT_EQ(found[0].causes, std::vector<ImplausibleCause>{ImplausibleCause::kSpinUpSwapY});
  }
  {  // 2B <-> 2D
    CalibrationResult r = Table2Result();
    Value(r, "wgx") = 2 * kWb_deg_h - 2.05;
    Value(r, "wkvy") = -0.26;
    const auto found = FindImplausible(r, Spec());
    ASSERT_EQ(found.size(), 1u);
    EXPECT_EQ(found[0].causes,
              std::vector<ImplausibleCause>{ImplausibleCause::kSpinHorizontalSwapX});
  }
  {  // the southern latitude given for a northern site: the fit's w_b is -w_b
    CalibrationResult r = Table2Result();
    r.site->earth_rate_vertical_deg_h = -kWb_deg_h;
    Value(r, "wgx") = 2.05 - 2 * kWb_deg_h;
    Value(r, "wgy") = 2.07 - 2 * kWb_deg_h;
    const auto found = FindImplausible(r, Spec());
    ASSERT_EQ(found.size(), 1u);
    EXPECT_EQ(found[0].causes, std::vector<ImplausibleCause>{ImplausibleCause::kHemisphere});
    // Without the site the images that involve w_b cannot be drawn: no cause, still refused.
    r.site.reset();
    const auto blind = FindImplausible(r, Spec());
    ASSERT_EQ(blind.size(), 1u);
    EXPECT_TRUE(blind[0].causes.empty());
  }
}

TEST(Plausibility, EveryStartAndNoHeldValue) {
  CalibrationResult r = Table2Result();
  r.gyros[0].drift_deg_h["s2"][1].value = 40.0;  // w0y of start s2
  r.gyros[0].parameters["wh"].value = 3.0;       // held, outside [-0.5, 0.5]: not a finding
  Value(r, "Kx") = 7.4932;                       // a factor 10: no image of this check's causes
  const auto found = FindImplausible(r, Spec());
  ASSERT_EQ(found.size(), 1u);
  EXPECT_EQ(Labels(found[0]), (std::vector<std::string>{"Kx", "w0y[s2]"}));
  EXPECT_TRUE(found[0].causes.empty());
}

TEST(Plausibility, TheRefusalNamesTheFieldEveryValueAndTheCause) {
  CalibrationResult r = Table2Result();
  Value(r, "Kx") = -74.932;
  Value(r, "Kyx") = 1.436;
  try {
    CheckPlausible(r, Spec(), "spec_file", {{"resume", "s"}});
    FAIL() << "accepted";
  } catch (const Error& e) {
    EXPECT_EQ(e.id(), "fit.implausible");
    EXPECT_EQ(e.kind(), ErrorKind::kUnanswerable);
    EXPECT_EQ(e.facts().field, "spec_file");
    EXPECT_EQ(e.facts().value, "spec.yaml");
    ASSERT_EQ(e.facts().remedies.size(), 1u);
    const std::string what = e.what();
    // The field as a token the front ends spell (the CLI --spec, Python spec=).
    EXPECT_NE(e.message_template().find(RequestField("spec_file")), std::string::npos);
    EXPECT_NE(what.find("Kx = -74.932 (sigma 0.05) deg/h/mA, plausible [50, 100]"),
              std::string::npos)
        << what;
    EXPECT_NE(what.find("polarity"), std::string::npos) << what;
    EXPECT_NE(what.find("x axis"), std::string::npos) << what;
    EXPECT_NE(what.find("Kx = 74.932"), std::string::npos) << what;  // undone
    EXPECT_EQ(what.find("swapped or mislabelled"), std::string::npos) << what;
  }
}

}  // namespace
}  // namespace dtg::app
