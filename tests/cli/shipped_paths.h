// The shipped data files the CLI tests feed to dtgcal, read from the source tree.
#pragma once

#include <string>

namespace dtg::test {

inline const std::string kData = std::string(DTG_SOURCE_DIR) + "/data/";
inline const std::string kExampleCsv = kData + "examples/table2-ideal.csv";
inline const std::string kExamplePassport = kData + "examples/table3-passport.json";
inline const std::string kShippedPlan = kData + "plans/eight-position.yaml";
inline const std::string kShippedGyro = kData + "gyros/table2.yaml";
inline const std::string kShippedSpec = kData + "specs/gvk6.yaml";
inline const std::string kKinematicStand = kData + "examples/kinematic-stand.yaml";

}  // namespace dtg::test
