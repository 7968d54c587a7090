// The sim backend's built-in Table 2 gyro is the shipped data/gyros/table2.yaml, field by field.
#include <gtest/gtest.h>

#include "dtg/hw/sim_backend/sim_backend.h"
#include "dtg/sim/gyro_description.h"

namespace dtg::hw {
namespace {

TEST(SimGyro, BuiltInTable2GyroEqualsTheDataFile) {
  const sim::GyroDescription built_in = Table2SimGyro();
  const sim::GyroDescription file =
      sim::ReadGyroDescriptionYaml(std::string(DTG_SOURCE_DIR) + "/data/gyros/table2.yaml");
  EXPECT_EQ(built_in.id, file.id);
  EXPECT_EQ(built_in.description, file.description);
  for (std::size_t i = 0; i < file.parameters.scale_deg_h_mA.size(); ++i)
    EXPECT_EQ(built_in.parameters.scale_deg_h_mA[i], file.parameters.scale_deg_h_mA[i]) << i;
  for (std::size_t i = 0; i < file.parameters.gdrift_deg_h_g.size(); ++i)
    EXPECT_EQ(built_in.parameters.gdrift_deg_h_g[i], file.parameters.gdrift_deg_h_g[i]) << i;
  EXPECT_EQ(built_in.parameters.wh_deg_h_g2, file.parameters.wh_deg_h_g2);
  EXPECT_EQ(built_in.w0_mean_deg_h, file.w0_mean_deg_h);
  EXPECT_EQ(built_in.noise.noise_current_sigma_mA, file.noise.noise_current_sigma_mA);
  EXPECT_EQ(built_in.noise.turn_on_spread_deg_h, file.noise.turn_on_spread_deg_h);
  EXPECT_EQ(built_in.noise.drift_random_walk_deg_h_per_rth,
            file.noise.drift_random_walk_deg_h_per_rth);
  EXPECT_EQ(built_in.noise.adc_bits, file.noise.adc_bits);
  EXPECT_EQ(built_in.noise.adc_range_mA, file.noise.adc_range_mA);
  EXPECT_EQ(built_in.noise.lock_repeatability_arcsec, file.noise.lock_repeatability_arcsec);
  // Values read off the file by eye, so that the comparison above cannot pass on two empty
  // descriptions: Kx, Kyx, w0x, the noise, the ADC and the stand's lock scatter.
  EXPECT_EQ(built_in.id, "GVK6-T2");
  EXPECT_DOUBLE_EQ(built_in.parameters.K()(0, 0), 74.932);
  EXPECT_DOUBLE_EQ(built_in.parameters.K()(1, 0), -1.436);
  EXPECT_DOUBLE_EQ(built_in.w0_mean_deg_h(0), -1.103);
  EXPECT_DOUBLE_EQ(built_in.noise.noise_current_sigma_mA, 0.01);
  EXPECT_EQ(built_in.noise.adc_bits, 10);
  EXPECT_DOUBLE_EQ(built_in.noise.lock_repeatability_arcsec, 30.0);
}

}  // namespace
}  // namespace dtg::hw
