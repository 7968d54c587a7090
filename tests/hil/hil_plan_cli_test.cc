// From outside, as an operator with the cheap stand would (issue 28): `dtgcal emulator --firmware`
// serves the reference firmware on its simulated chip, and `dtgcal run` runs the seed's eight
// positions against it unchanged, over TCP and over a pty; the exported data, solved, give the
// simulated gyro back. The plan's dwell is 10 s and its settling 5 s (the full plan:
// scripts/hil_plan.sh); over the pty two of its positions. A real stand's base is turned by hand:
// the run asks once, and standard input's Enter confirms.
#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>
#include <utility>
#include <vector>

#include "dtg/hw/protocol/codec.h"
#include "hw/tcp_test_client.h"
#include "support/child_process.h"
#include "support/clean_table2_gyro.h"
#include "support/test_support.h"

namespace dtg::hw {
namespace {

using dtg::test::ReadFile;
using dtg::test::RunDtgcal;
using dtg::test::ScratchDir;
using test::ChildProcess;
using test::StartEmulator;

const char* const kGyroYaml = dtg::test::kCleanTable2GyroYaml;
const std::map<std::string, double>& kTruth = dtg::test::kTable2Truth;

std::string ShortPlan(const ScratchDir& dir) {
  std::string plan = ReadFile(std::string(DTG_SOURCE_DIR) + "/data/plans/eight-position.yaml");
  plan.replace(plan.find("dwell_s: 60"), 11, "dwell_s: 10");
  plan.replace(plan.find("settle_s: 30"), 12, "settle_s: 5 ");
  dir.Write("short.yaml", plan);
  return dir.File("short.yaml");
}

// Runs the plan against `backend`, exports, solves; every parameter within 4.5 reported sigmas,
// and each row's batch-means sigma says the per-sample scatter holds the 10-bit quantisation.
void RunAndRecover(const ScratchDir& dir, const std::string& backend) {
  const std::string db = dir.File("a.db");
  const auto r = RunDtgcal({"run", "--plan", ShortPlan(dir), "--lat", "55.75", "--backend", backend,
                            "--archive", db, "--session", "fw", "--operator", "HIL test"},
                           "\n");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.err.find("turn the stand's base to 0 deg azimuth"), std::string::npos) << r.err;
  const auto e = RunDtgcal({"export", db, "--session", "fw", "--csv", dir.File("m.csv")});
  ASSERT_EQ(e.exit_code, 0) << e.err;
  const auto s =
      RunDtgcal({"solve", dir.File("m.csv"), "--lat", "55.75", "--json", dir.File("r.json")});
  ASSERT_EQ(s.exit_code, 0) << s.err;
  const nlohmann::json p =
      nlohmann::json::parse(ReadFile(dir.File("r.json")))["gyros"][0]["parameters"];
  for (const auto& [name, truth] : kTruth) {
    const double value = p[name]["value"].get<double>(), sigma = p[name]["sigma"].get<double>();
    EXPECT_GT(sigma, 0.0) << name;
    EXPECT_LT(std::abs(value - truth), 4.5 * sigma) << name << " = " << value << " +- " << sigma;
  }
  // sigma_J x sqrt(samples): the per-sample scatter, sqrt(0.002^2 + (2^-8)^2 / 12) mA with the
  // converter against 0.002 mA without; the mean of 16 batch-means estimates (each ~18 %)
  std::istringstream csv(ReadFile(dir.File("m.csv")));
  std::string line;
  double sum = 0.0;
  int n = 0;
  while (std::getline(csv, line)) {
    if (line.rfind("TEST-G1,", 0) != 0) continue;
    std::vector<std::string> f;
    std::istringstream l(line);
    for (std::string x; std::getline(l, x, ',');) f.push_back(x);
    const double samples = std::stod(f[11]);
    sum += std::stod(f[8]) * std::sqrt(samples) + std::stod(f[9]) * std::sqrt(samples);
    n += 2;
  }
  ASSERT_EQ(n, 16);
  const double scatter = sum / n, quantised = std::sqrt(4e-6 + std::pow(1.0 / 256.0, 2) / 12.0);
  EXPECT_NEAR(scatter / quantised, 1.0, 0.15) << scatter;
}

TEST(HilPlan, TcpRunsTheEightPositionsThroughTheFirmware) {
  ScratchDir dir;
  dir.Write("g.yaml", kGyroYaml);
  ChildProcess emulator({"emulator", "--firmware", DTG_FIRMWARE_ELF, "--tcp", "127.0.0.1:0",
                         "--gyro", dir.File("g.yaml")});
  RunAndRecover(dir, "tcp:" + StartEmulator(emulator));
}

// Over a pty (the serial link at 115200 baud): the first start's two positions, every sample
// stored (the recovery of the gyro is the TCP test's; the link is what differs).
TEST(HilPlan, PtyRunsAPlanThroughTheFirmware) {
  ScratchDir dir;
  dir.Write("g.yaml", kGyroYaml);
  std::string plan = ReadFile(ShortPlan(dir));
  plan.replace(plan.find("      - {label: 1C"),
               plan.find("  - id: s2") - plan.find("      - {label: 1C"), "");
  plan.erase(plan.find("  - id: s2"));
  dir.Write("two.yaml", plan);
  ChildProcess emulator(
      {"emulator", "--firmware", DTG_FIRMWARE_ELF, "--pty", "--gyro", dir.File("g.yaml")});
  const std::string device = StartEmulator(emulator);
  ASSERT_EQ(device.rfind("/dev/pts/", 0), 0u);
  const auto r = RunDtgcal(
      {"run", "--plan", dir.File("two.yaml"), "--lat", "55.75", "--backend", "serial:" + device,
       "--archive", dir.File("a.db"), "--session", "pty", "--operator", "HIL test"},
      "\n");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto e =
      RunDtgcal({"export", dir.File("a.db"), "--session", "pty", "--csv", dir.File("m.csv")});
  ASSERT_EQ(e.exit_code, 0) << e.err;
  const std::string csv = ReadFile(dir.File("m.csv"));
  EXPECT_NE(csv.find("TEST-G1,s1,1A,0,0,0,"), std::string::npos) << csv;
  EXPECT_NE(csv.find("TEST-G1,s1,1B,0,90,0,"), std::string::npos) << csv;
  EXPECT_NE(csv.find(",1000,10"), std::string::npos) << csv;  // 1000 samples, 10 s
}

// Hostile lines to the firmware's port (through the emulator's server, as a client sends them):
// each gets its documented error, with a good CRC, and the firmware keeps serving.
TEST(HilPlan, HostileLinesOnThePortGetDocumentedErrors) {
  ScratchDir dir;
  ChildProcess emulator({"emulator", "--firmware", DTG_FIRMWARE_ELF, "--tcp", "127.0.0.1:0"});
  test::TcpTestClient client(StartEmulator(emulator));
  const std::vector<std::pair<std::string, std::string>> exchanges = {
      {std::string("\x01\x7f\xff") + "STAND:POS?\n", "ERR -113,"},
      {std::string(5000, 'A') + "\n",
       "ERR -223,\"Too much data; command line longer than 4096 bytes"},
      {"GYRO:DRIVE ON\n", "OK"},
      {"STAND:MOVE XI,1\n", "ERR -221,"},
      {"STAND:MOVE XI,1e9\n", "ERR -104,"},
      {"DATA:FETCH? -5,0,0\n", "ERR -222,"},
      {"DATA:FETCH? 0,5000,6000\n",
       "ERR -222,\"Data out of range; DATA:FETCH? MIN above the buffer"},
      {"STAND:BASE 90\n", "ERR -113,"},
      {"SYST:ERR?\n", "-113,"},
      {"*IDN?\n", "DTGLAB,DTG-STAND-FW,HIL-STAND-1,"}};
  for (const auto& [line, reply] : exchanges) {
    SCOPED_TRACE(line.substr(0, 40));
    ASSERT_TRUE(client.Send(line));
    const std::string frame = client.ReadLine(30.0);
    std::string payload;
    ASSERT_TRUE(protocol::UnframeLine(frame.substr(0, frame.size() - 1), &payload)) << frame;
    EXPECT_EQ(payload.rfind(reply, 0), 0u) << payload;
  }
}

// Something that is not the firmware's ELF is refused before anything listens.
TEST(HilPlan, ANonFirmwareIsRefused) {
  ScratchDir dir;
  dir.Write("not.elf", "not an ELF\n");
  const auto r = RunDtgcal({"emulator", "--firmware", dir.File("not.elf"), "--tcp", "127.0.0.1:0"});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("is not an AVR executable"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("[request.firmware]"), std::string::npos) << r.err;
}

}  // namespace
}  // namespace dtg::hw
