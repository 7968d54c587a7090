// The reference firmware on its simulated chip, seen from the harness's side of the pins: the
// converter's codes the harness gave are the currents the firmware reports, to the bit; the
// sample clock is the crystal's and its jitter is bounded; the 10-bit quantisation is in the
// samples' scatter; the stack stays within its budget. Numbers measured here are in
// docs/firmware.md.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numeric>

#include "firmware/compliance_table.h"
#include "hil_support.h"

namespace dtg::hw::hil {
namespace {

using test::CleanGyroOptions;
using test::Fetch;
using test::MeasureAt;
using test::Query;

TEST(HilConditioning, EveryCodeReachesTheChipAsItself) {
  const Conditioning c;
  EXPECT_NEAR(c.Step_mA(), 1.0 / 256.0, 1e-15);  // board_config.h: 2^-8 mA
  EXPECT_EQ(c.Code(0.0), 512);
  EXPECT_EQ(c.Code(-1.0 / 512.0), 511);  // half a step below zero
  EXPECT_EQ(c.Code(5.0), 1023);          // the converter saturates
  EXPECT_EQ(c.Code(-5.0), 0);
  for (int code = 0; code < 1024; ++code) {
    // simavr: floor(mV x 1023 / AREF_mV), AREF 4096 mV
    const std::uint32_t mV = c.SimavrMillivolts(code);
    EXPECT_EQ(static_cast<int>(mV * 1023u / 4096u), code) << mV;
    // the code's centre current converts back to the code
    EXPECT_EQ(c.Code((code + 0.5 - 512.0) / 256.0), code);
  }
}

class HilChip : public ::testing::Test {
 protected:
  HilChip() : device_(CleanGyroOptions()) {}
  FirmwareDevice device_;
};

// What the firmware reports for sample seq is the codes the harness handed to the k-th pair of
// conversions: (code + 1/2 - 512) / 256 mA, exactly.
TEST_F(HilChip, ReportsTheConvertedCodesExactly) {
  MeasureAt(device_, 0, 2);
  // a move and a spin-up: the chip mostly asleep (the simulation's speed, docs/firmware.md)
  std::printf("idle: chip %.1f s in %.3f s wall: %.0f chip-s per wall-s\n", device_.ChipSeconds(),
              device_.RunWallSeconds(), device_.ChipSeconds() / device_.RunWallSeconds());
  const std::uint64_t next = std::stoull(Query(device_, "DATA:NEXT?"));
  const std::vector<CurrentSample> s = Fetch(device_, next, 500, 500);
  ASSERT_EQ(s.size(), 500u);
  const std::vector<int>& a = device_.stand().ConversionCodes(0);
  const std::vector<int>& b = device_.stand().ConversionCodes(1);
  for (const CurrentSample& x : s) {
    ASSERT_LT(x.seq, b.size());
    EXPECT_EQ(x.Jx_mA, (a[x.seq] + 0.5 - 512.0) / 256.0) << x.seq;
    EXPECT_EQ(x.Jy_mA, (b[x.seq] + 0.5 - 512.0) / 256.0) << x.seq;
    EXPECT_EQ(x.t_s, static_cast<double>(x.seq + 1) / 100.0);
  }
  EXPECT_EQ(device_.stand().XiMotionUnsafeSteps(), 0);
}

// Conversions start in Timer1's interrupt: the period is the crystal's (160000 cycles at 100 Hz)
// without drift; the interrupt's latency varies with what the CPU was doing (another interrupt,
// a critical section), measured here while a block streams out and commands arrive.
TEST_F(HilChip, SampleClockIsTheCrystalsAndItsJitterIsBounded) {
  MeasureAt(device_, 0, 0);
  device_.stand().ClearRecords();
  const std::uint64_t next = std::stoull(Query(device_, "DATA:NEXT?"));
  for (int k = 0; k < 3; ++k) {
    Fetch(device_, next + 1000 * k, 1000, 1000);  // each block streams while the next is sampled
    Query(device_, "GYRO:STAT?");
  }
  const std::vector<std::uint64_t>& c0 = device_.stand().ConversionCycles(0);
  const std::vector<std::uint64_t>& c1 = device_.stand().ConversionCycles(1);
  ASSERT_GT(c0.size(), 3000u);
  constexpr double kPeriod = SimulatedChip::kClock_hz / 100.0;
  std::vector<double> late(c0.size());  // each start against the first one's grid, cycles
  for (std::size_t k = 0; k < c0.size(); ++k)
    late[k] = static_cast<double>(c0[k] - c0[0]) - kPeriod * static_cast<double>(k);
  const auto [lo, hi] = std::minmax_element(late.begin(), late.end());
  const double jitter_cycles = *hi - *lo;
  // no drift: the last start lies on the first one's grid within the jitter
  EXPECT_LE(std::abs(late.back()), jitter_cycles);
  // a few interrupts' worth (~100 cycles each): well below the 104 us between the two channels
  EXPECT_LT(jitter_cycles, 400.0);
  double ch1_delay = 0.0;
  for (std::size_t k = 0; k < std::min(c0.size(), c1.size()); ++k)
    ch1_delay += static_cast<double>(c1[k] - c0[k]);
  ch1_delay /= static_cast<double>(std::min(c0.size(), c1.size()));
  // 13 ADC clocks of 128 CPU cycles, and the completion interrupt's entry
  EXPECT_GT(ch1_delay, 1664.0);
  EXPECT_LT(ch1_delay, 1664.0 + 200.0);
  RecordProperty("jitter_us", std::to_string(jitter_cycles / 16.0));
  RecordProperty("channel_delay_us", std::to_string(ch1_delay / 16.0));
  std::printf("sample clock: %zu conversions, jitter %.0f cycles (%.2f us), Jy %.1f us after Jx\n",
              c0.size(), jitter_cycles, jitter_cycles / 16.0, ch1_delay / 16.0);
}

// The scatter of samples at a still position is the reading noise and the quantisation:
// sigma^2 + q^2 / 12 with q = 2^-8 mA (Sheppard); without the converter it would be sigma alone.
TEST_F(HilChip, QuantisationIsInTheSamplesScatter) {
  MeasureAt(device_, 0, 0);
  Fetch(device_, std::stoull(Query(device_, "DATA:NEXT?")), 500, 500);  // 5 s for the loop
  const std::uint64_t first = std::stoull(Query(device_, "DATA:NEXT?"));
  std::vector<CurrentSample> s;
  for (int k = 0; k < 3; ++k) {
    const std::vector<CurrentSample> part = Fetch(device_, first + 1000 * k, 1000, 1000);
    s.insert(s.end(), part.begin(), part.end());
  }
  ASSERT_EQ(s.size(), 3000u);
  const double sigma = 0.002, q = 1.0 / 256.0;
  const double expected = std::sqrt(sigma * sigma + q * q / 12.0);
  for (int axis = 0; axis < 2; ++axis) {
    std::vector<double> j;
    for (const CurrentSample& x : s) j.push_back(axis == 0 ? x.Jx_mA : x.Jy_mA);
    const double mean = std::accumulate(j.begin(), j.end(), 0.0) / j.size();
    double ss = 0.0;
    for (double v : j) ss += (v - mean) * (v - mean);
    const double sd = std::sqrt(ss / (j.size() - 1));
    const double se = expected / std::sqrt(2.0 * (j.size() - 1));  // of a standard deviation
    EXPECT_NEAR(sd, expected, 4.5 * se) << "axis " << axis;
    EXPECT_GT(sd, sigma + 4.5 * se) << "axis " << axis << ": no quantisation in the scatter?";
    std::printf("axis %d: scatter %.3f uA, sigma %.3f uA, with q^2/12 %.3f uA\n", axis, sd * 1e3,
                sigma * 1e3, expected * 1e3);
  }
}

// The busiest the firmware gets (the largest block, hostile lines, every command) against the
// stack's budget of fw_size_test.cc.
TEST_F(HilChip, StackStaysWithinItsBudget) {
  MeasureAt(device_, 0, 0);
  const std::uint64_t next = std::stoull(Query(device_, "DATA:NEXT?"));
  Fetch(device_, next, 1884, 1884);
  for (const char* c : {"*IDN?", "SYST:TIME?", "SYST:TIMING?", "STAND:POS?", "STAND:MOT? XI",
                        "GYRO:STAT?", "DATA:RATE?", "DATA:DEPTH?", "SYST:ERR?", "FOO",
                        "DATA:FETCH? 0,1,1", "STAND:MOVE XI,1", "SYST:ERR?", "SYST:ERR?"})
    EXPECT_FALSE(Query(device_, c).empty()) << c;
  EXPECT_FALSE(Query(device_, std::string(5000, 'x')).empty());  // -223
  const int peak = device_.stand().StackPeakBytes();
  EXPECT_GT(peak, 0);
  EXPECT_LT(peak, 1024);
  // the peak docs/firmware.md states (the simulation is deterministic: the same build, the same)
  const std::string docs =
      firmware::test::ReadText(std::string(DTG_SOURCE_DIR) + "/docs/firmware.md");
  const std::string row = "| stack, peak measured on the simulated chip | ";
  ASSERT_NE(docs.find(row), std::string::npos);
  EXPECT_NEAR(std::stod(docs.substr(docs.find(row) + row.size())), peak, 0.1 * peak);
  RecordProperty("stack_peak_bytes", peak);
  std::printf("stack peak %d bytes; chip %.1f s in %.2f s wall: %.0f chip-s per wall-s\n", peak,
              device_.ChipSeconds(), device_.RunWallSeconds(),
              device_.ChipSeconds() / device_.RunWallSeconds());
}

}  // namespace
}  // namespace dtg::hw::hil
