// The gyro description reader: the shipped file, and bad input named by file:line:column.
#include <gtest/gtest.h>

#include "dtg/error.h"
#include "dtg/sim/gyro_description.h"
#include "sim_test_helpers.h"
#include "support/test_support.h"

namespace dtg::sim {
namespace {

std::string Message(const std::string& yaml) {
  try {
    ParseGyroDescriptionYaml(yaml, "g.yaml");
  } catch (const Error& e) {
    EXPECT_EQ(e.kind(), ErrorKind::kBadInput);
    return e.what();
  }
  return "accepted";
}

TEST(GyroDescription, ShippedTable2IsTheSeedsGyro) {
  const GyroDescription g = test::ShippedTable2Gyro();
  const GyroParameters t2 = dtg::test::Table2Gyro();
  EXPECT_EQ(g.parameters.scale_deg_h_mA, t2.scale_deg_h_mA);
  EXPECT_EQ(g.parameters.gdrift_deg_h_g, t2.gdrift_deg_h_g);
  EXPECT_EQ(g.noise.adc_bits, 10);
  EXPECT_DOUBLE_EQ(g.noise.AdcStep_mA(), 4.0 / 1024);
  EXPECT_DOUBLE_EQ(g.noise.lock_repeatability_arcsec, 30.0);
  EXPECT_EQ(g.id, "GVK6-T2");
}

TEST(GyroDescription, DefaultsAndMinimalFile) {
  const GyroDescription g = ParseGyroDescriptionYaml("Kx: 75\nKy: 74\n", "g.yaml");
  EXPECT_EQ(g.id, "gyro");
  EXPECT_EQ(g.noise.adc_bits, 0);
  EXPECT_DOUBLE_EQ(g.noise.lock_repeatability_arcsec, 30.0);
  EXPECT_DOUBLE_EQ(g.parameters.wh_deg_h_g2, 0.0);
}

// Range errors at their key's line and column, not at the mapping's first line (issue 29).
TEST(GyroDescription, RangeErrorsNameTheirKeysLine) {
  EXPECT_EQ(Message("id: G\n# comment\nKy: 74\nKx: 1e9\n").rfind("g.yaml:4:5: Kx = ", 0), 0u);
  EXPECT_EQ(Message("Kx: 75\nKy: 74\n\n\nlock_repeatability_arcsec: 1e308\n")
                .rfind("g.yaml:5:28: lock_repeatability_arcsec", 0),
            0u);
  EXPECT_EQ(Message("Kx: 75\nKy: 74\nwgy: 2\nw0x: -2e4\n").rfind("g.yaml:4:6: w0x", 0), 0u);
  EXPECT_EQ(Message("id: G\nKy: 74\nKx: -75\n").rfind("g.yaml:3:5: the scale matrix", 0), 0u);
}

TEST(GyroDescription, BadInputNamesFileLineColumn) {
  EXPECT_NE(Message("Kx: 75\nKy: 74\nKz: 3\n").find("g.yaml:3:1: unknown key 'Kz'"),
            std::string::npos);
  EXPECT_NE(Message("Kx: 75\nKy: seventy\n").find("g.yaml:2:5: Ky must be a finite number"),
            std::string::npos);
  EXPECT_NE(Message("Kx: 75\nKy: .nan\n").find("g.yaml:2:5"), std::string::npos);
  EXPECT_NE(Message("Kx: 75\n").find("Kx and Ky"), std::string::npos);
  EXPECT_NE(Message("Kx: 75\nKy: 74\nadc_bits: 10\n").find("adc_range_mA"), std::string::npos);
  EXPECT_NE(Message("Kx: 75\nKy: 74\nadc_bits: 10.5\n").find("g.yaml:3:11"), std::string::npos);
  // No converter is not a converter of 0 bits: the key is left out for an ideal channel.
  EXPECT_NE(Message("Kx: 75\nKy: 74\nadc_bits: 0\n").find("1..32"), std::string::npos);
  EXPECT_NE(Message("Kx: 75\nKy: 74\nadc_bits: 33\n").find("1..32"), std::string::npos);
  EXPECT_NE(Message("Kx: 75\nKy: -74\n").find("scale matrix"), std::string::npos);
  EXPECT_NE(Message("Kx: 75\nKy: 74\nnoise_current_sigma_mA: -1\n").find(">= 0"),
            std::string::npos);
  EXPECT_NE(Message("Kx: [75\n").find("g.yaml:"), std::string::npos);
  EXPECT_NE(Message("- 1\n- 2\n").find("mapping"), std::string::npos);
  EXPECT_NE(Message("").find("empty"), std::string::npos);
  EXPECT_NE(Message("Kx: 75\nKy: 74\nKx: 76\n").find("g.yaml:3:1: key 'Kx' given twice"),
            std::string::npos);
  EXPECT_NE(Message("format: dtg-gyro/2\nKx: 1\nKy: 1\n").find("g.yaml:1:9"), std::string::npos);
}

}  // namespace
}  // namespace dtg::sim
