// The Table 2 gyro with a clean stand (no lock scatter) and a small reading noise, as the
// end-to-end tests over a stand link simulate it (tests/cli/hw_end_to_end_test.cc, the firmware's
// tests/hil/hil_plan_cli_test.cc): the reported sigmas are then the whole error budget, and
// "within the sigmas" is a sharp test. kTable2Truth: the gyro's parameters in the contract's
// units (deg/h/mA, deg/h, deg/h/g), what a solve of its data must give back.
#pragma once

#include <map>
#include <string>

namespace dtg::test {

inline constexpr const char* kCleanTable2GyroYaml = R"(id: TEST-G1
Kx: 74.932
Ky: 74.437
Kxy: 1.502
Kyx: -1.436
wgx: 2.050
wgy: 2.070
wkvx: 0.279
wkvy: 0.260
w0x: -1.101
w0y: -0.881
turn_on_spread_deg_h: 0.02
noise_current_sigma_mA: 0.002
lock_repeatability_arcsec: 0
)";

inline const std::map<std::string, double> kTable2Truth = {
    {"Kx", 74.932}, {"Ky", 74.437}, {"Kxy", 1.502},  {"Kyx", -1.436},
    {"wgx", 2.050}, {"wgy", 2.070}, {"wkvx", 0.279}, {"wkvy", 0.260}};

}  // namespace dtg::test
