// dtg-gyro-spec/1: what is accepted and how each kind of mistake is refused.
#include "dtg/app/gyro_spec.h"

#include <gtest/gtest.h>

#include "dtg/error.h"
#include "support/test_support.h"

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

// "id: message" of the refusal, "" when accepted.
std::string RefusalOf(const std::string& text) {
  try {
    ParseGyroSpec(text, "spec.yaml");
  } catch (const Error& e) {
    return e.id() + ": " + e.what();
  }
  return "";
}

// The refusal is spec.schema and names the line the mistake is on (file:line:column).
void ExpectSchemaAtLine(const std::string& text, int line, const std::string& words) {
  const std::string got = RefusalOf(text);
  EXPECT_EQ(got.rfind("spec.schema: spec.yaml:" + std::to_string(line) + ":", 0), 0u) << got;
  EXPECT_NE(got.find(words), std::string::npos) << got;
}

constexpr const char* kHead = "format: dtg-gyro-spec/1\nparameters:\n";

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

TEST(GyroSpec, ReadsPlausibleRangesWithOrWithoutLimits) {
  const GyroSpec s =
      ParseGyroSpec(std::string(kHead) +
                        "  Kx: {nominal: 75.0, tolerance: 0.5, plausible: [50, 100]}\n"
                        "  wgx: {plausible: [-10, 10]}\n"
                        "  w0y: {plausible: [-.inf, 5]}\n",
                    "spec.yaml");
  // A parameter with plausible only gets no limits: nothing for the certificate to decide on.
  ASSERT_EQ(s.limits.size(), 1u);
  EXPECT_DOUBLE_EQ(s.limits.at("Kx").low(), 74.5);
  ASSERT_EQ(s.plausible.size(), 3u);
  EXPECT_EQ(s.plausible.at("Kx").low, 50.0);
  EXPECT_EQ(s.plausible.at("Kx").high, 100.0);
  EXPECT_TRUE(s.plausible.at("wgx").Contains(-10.0));  // closed
  EXPECT_FALSE(s.plausible.at("wgx").Contains(10.5));
  EXPECT_TRUE(s.plausible.at("w0y").Contains(-1e300));  // a bound of the sign only
  EXPECT_FALSE(s.plausible.at("w0y").Contains(5.5));
}

TEST(GyroSpec, RefusesBadPlausibleRangesAtTheirLine) {
  // Line 3 is the first parameter's line (kHead is two lines).
  ExpectSchemaAtLine(std::string(kHead) + "  Kx: {plausible: [100, 50]}\n", 3,
                     "low above its high");
  ExpectSchemaAtLine(std::string(kHead) +
                         "  Kx: {nominal: 75, tolerance: 1}\n"
                         "  Ky: {plausible: [fifty, 100]}\n",
                     4, "Ky.plausible low is not a number");
  ExpectSchemaAtLine(std::string(kHead) + "  Kx: {plausible: [50, .nan]}\n", 3, "NaN");
  ExpectSchemaAtLine(std::string(kHead) + "  Kx: {plausible: [50]}\n", 3, "[low, high]");
  ExpectSchemaAtLine(std::string(kHead) + "  Kx: {plausible: 75}\n", 3, "[low, high]");
  ExpectSchemaAtLine(std::string(kHead) + "  Kx: {plausible: [50, 100, 150]}\n", 3, "[low, high]");
  ExpectSchemaAtLine(std::string(kHead) + "  Kx: {}\n", 3, "and/or plausible");
  ExpectSchemaAtLine(std::string(kHead) + "  Kx: {nominal: 75, plausible: [50, 100]}\n", 3,
                     "both nominal and tolerance");
  // Limits 74..76 outside [80, 100]: a value that passes would be refused as implausible.
  ExpectSchemaAtLine(
      std::string(kHead) + "  Kx: {nominal: 75, tolerance: 1, plausible: [80, 100]}\n", 3,
      "not inside the plausible range");
  EXPECT_EQ(IdOf(std::string(kHead) + "  Kx: {plausible: [50, 100], typical: 75}\n"),
            "spec.schema");
}

TEST(GyroSpec, TheShippedSpecificationReads) {
  const GyroSpec s = ReadGyroSpec(std::string(DTG_SOURCE_DIR) + "/data/specs/gvk6.yaml");
  // The seed's Table 2 gyro (data/gyros/table2.yaml) is plausible and within the limits.
  EXPECT_TRUE(s.plausible.at("Kx").Contains(74.932));
  EXPECT_TRUE(s.plausible.at("Ky").Contains(74.437));
  EXPECT_LE(s.limits.at("Ky").low(), 74.437);
  EXPECT_FALSE(s.plausible.at("Kx").Contains(-74.932));  // a reversed axis is not
}

TEST(GyroSpec, PlausibleRangesAloneHaveNoLimitsForTheCertificate) {
  test::ScratchDir dir;
  dir.Write("p.yaml", std::string(kHead) + "  Kx: {plausible: [50, 100]}\n");
  EXPECT_EQ(ReadGyroSpec(dir.File("p.yaml")).plausible.size(), 1u);
  try {
    ReadGyroSpecWithLimits(dir.File("p.yaml"));
    ADD_FAILURE() << "accepted";
  } catch (const Error& e) {
    EXPECT_EQ(e.id(), "spec.no-limits");
  }
}

}  // namespace
}  // namespace dtg::app
