// dtg-gyro-spec/1: what is accepted and how each kind of mistake is refused.
#include "dtg/app/gyro_spec.h"

#include <gtest/gtest.h>

#include "dtg/error.h"

namespace dtg::app {
namespace {

std::string IdOf(const std::string& text) {
  try {
    ParseGyroSpec(text, "spec.yaml");
  } catch (const Error& e) {
    return e.id();
  }
  return "";
}

TEST(GyroSpec, ReadsLimitsPerParameter) {
  const GyroSpec s = ParseGyroSpec(
      "format: dtg-gyro-spec/1\nname: acceptance\nparameters:\n"
      "  Kx: {nominal: 75.0, tolerance: 0.5}\n  w0y: {nominal: 0, tolerance: 2}\n",
      "spec.yaml");
  EXPECT_EQ(s.name, "acceptance");
  ASSERT_EQ(s.limits.size(), 2u);
  EXPECT_DOUBLE_EQ(s.limits.at("Kx").low(), 74.5);
  EXPECT_DOUBLE_EQ(s.limits.at("Kx").high(), 75.5);
  EXPECT_DOUBLE_EQ(s.limits.at("w0y").high(), 2.0);
}

TEST(GyroSpec, RefusesMistakesWithTheirIds) {
  EXPECT_EQ(IdOf("parameters: {Kx: {nominal: 1, tolerance: 1}}\n"), "spec.format");
  EXPECT_EQ(IdOf("format: dtg-gyro-spec/1\nparameters: {Kz: {nominal: 1, tolerance: 1}}\n"),
            "spec.parameter");
  EXPECT_EQ(IdOf("format: dtg-gyro-spec/1\nparameters: {Kx: {nominal: 1, tolerance: -1}}\n"),
            "spec.schema");
  EXPECT_EQ(IdOf("format: dtg-gyro-spec/1\nparameters: {Kx: {nominal: 1}}\n"), "spec.schema");
  EXPECT_EQ(IdOf("format: dtg-gyro-spec/1\nparameters: {Kx: {nominal: x, tolerance: 1}}\n"),
            "spec.schema");
  EXPECT_EQ(IdOf("format: dtg-gyro-spec/1\nparameters: {Kx: {nominal: 1, tolerance: 1, u: 2}}\n"),
            "spec.schema");
  EXPECT_EQ(IdOf("format: dtg-gyro-spec/1\nlimits: {}\n"), "spec.schema");
}

}  // namespace
}  // namespace dtg::app
