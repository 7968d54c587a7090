// The libraries' neutral errors worded by the command line (src/cli/field_flags.cc): a bad value
// of a request field exits 2 with the field's id (request.<field>, or the area's established id)
// and names the option that fills it, with the exceptions where the option is not the field's
// name (--tcp for address, --sample-rate, --position, --out, --spec, --no-pdf, ARCHIVE).
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "support/test_support.h"

namespace dtg::test {
namespace {

// Runs `args`; expects exit 2, "[id]" and every one of `words` on stderr.
void ExpectRefused(const std::vector<std::string>& args, const std::string& id,
                   const std::vector<std::string>& words) {
  const CommandResult r = RunDtgcal(args);
  std::string line;
  for (const std::string& a : args) line += a + " ";
  EXPECT_EQ(r.exit_code, 2) << line << "\n" << r.err;
  EXPECT_NE(r.err.find("[" + id + "]"), std::string::npos) << line << "\n" << r.err;
  for (const std::string& w : words)
    EXPECT_NE(r.err.find(w), std::string::npos) << line << ": '" << w << "'\n" << r.err;
}

TEST(RequestFieldsCli, Export) {
  ScratchDir d;
  const std::string a = d.File("a.db"), csv = d.File("m.csv");
  ExpectRefused({"export", a, "--session", "s", "--csv", csv, "--batches", "1"}, "request.batches",
                {"--batches=1 is outside [2, 1000]"});
  ExpectRefused({"export", a, "--session", "s", "--csv", csv, "--lock-repeatability-arcsec", "-2"},
                "request.lock_repeatability_arcsec",
                {"--lock-repeatability-arcsec=-2 is outside [0, 3600] arcsec"});
  ExpectRefused({"export", a, "--session", "s", "--samples", a}, "request.output-clash",
                {"--samples " + a, "ARCHIVE " + a});
  EXPECT_FALSE(FileExists(a));  // refused before the archive is opened
}

TEST(RequestFieldsCli, Emulator) {
  ExpectRefused({"emulator"}, "request.address", {"--tcp", "--pty"});
  ExpectRefused({"emulator", "--tcp", "127.0.0.1:0", "--pty"}, "request.address",
                {"--tcp and --pty exclude each other"});
  ExpectRefused({"emulator", "--tcp", "127.0.0.1:0", "--sample-rate", "0"},
                "request.sample_rate_hz", {"--sample-rate=0 is outside (0, 10000] Hz"});
  ExpectRefused({"emulator", "--tcp", "127.0.0.1:0", "--idle-timeout-s", "-1"},
                "request.idle_timeout_s", {"--idle-timeout-s=-1"});
  ExpectRefused({"emulator", "--tcp", "127.0.0.1:0", "--time-scale", "fast"}, "request.time_scale",
                {"--time-scale must be 'max'", "'fast'"});
  ExpectRefused({"emulator", "--tcp", "127.0.0.1:0", "--faults", "garble:p=2"}, "faults.bad-number",
                {"--faults: 'garble:p=2': p must lie in [0, 1]"});
  ExpectRefused({"emulator", "--tcp", "127.0.0.1:0", "--sim-model", "quantum"}, "sim.model",
                {"--sim-model='quantum' is not one of physics, first-order"});
  ExpectRefused({"emulator", "--tcp", "10.0.0.1:5025"}, "emulator.address",
                {"--tcp '10.0.0.1:5025'", "loopback"});
}

TEST(RequestFieldsCli, RunChecksItsBackendBeforeTheArchive) {
  ScratchDir d;
  const std::string a = d.File("a.db");
  ExpectRefused({"run", "--backend", "modem", "--archive", a}, "request.backend",
                {"--backend 'modem' is not one of sim, serial:DEV, tcp:HOST:PORT"});
  ExpectRefused({"run", "--backend", "tcp:host", "--archive", a, "--lat", "55"}, "request.backend",
                {"--backend 'tcp:host'"});
  ExpectRefused({"run", "--reply-timeout", "0", "--archive", a}, "request.reply_timeout_s",
                {"--reply-timeout=0 is outside (0, 86400] s"});
  ExpectRefused({"run", "--time-scale", "0", "--archive", a}, "request.time_scale",
                {"--time-scale"});
  ExpectRefused({"run", "--faults", "stuck", "--archive", a}, "faults.missing-key",
                {"--faults: 'stuck' needs move=VALUE"});
  EXPECT_FALSE(FileExists(a));
}

TEST(RequestFieldsCli, ASessionNameTakenNamesTheResume) {
  ScratchDir d;
  const std::string a = d.File("a.db");
  const std::vector<std::string> run = {
      "run", "--seed", "1", "--sim-model", "first-order", "--archive", a, "--session", "s1"};
  ASSERT_EQ(RunDtgcal(run).exit_code, 0);
  ExpectRefused(run, "archive.session-exists", {"resume it (--resume s1)", "another --session"});
}

TEST(RequestFieldsCli, SessionsHistoryReport) {
  ScratchDir d;
  const std::string a = d.File("a.db");
  ExpectRefused({"sessions", ""}, "request.archive", {"ARCHIVE is required"});
  ExpectRefused({"history", a, "--gyro", ""}, "request.gyro", {"--gyro is required"});
  ExpectRefused({"history", a, "--gyro", "g", "--json", d.File("h"), "--plot", d.File("h")},
                "request.output-clash", {"--plot", "--json"});
  ExpectRefused({"report", a, "--session", "s", "--out", "", "--no-pdf"}, "request.out_dir",
                {"--out is required"});
  ExpectRefused({"report", a, "--session", "s", "--out", d.File("c"), "--no-pdf", "--spec",
                 d.File("c/certificate.json")},
                "request.output-clash", {"--out", "--spec"});
  EXPECT_FALSE(FileExists(a));
}

TEST(RequestFieldsCli, Allan) {
  ScratchDir d;
  std::string text = "start,position,t_s,Jx_mA,Jy_mA\n";
  for (int i = 0; i < 32; ++i) text += "s1,1A," + std::to_string(i * 0.01) + ",1,2\n";
  d.Write("raw.csv", text);
  const std::string raw = d.File("raw.csv");
  ExpectRefused({"allan", raw, "--unit", "deg/h"}, "allan.no-calibration",
                {"--unit deg/h", "--calibration"});
  ExpectRefused({"allan", raw, "--json", raw}, "request.output-clash",
                {"--json " + raw, "SAMPLES " + raw});
  ExpectRefused({"allan", raw, "--plot", d.File("p"), "--json", d.File("p.svg")},
                "request.output-clash", {"--plot", "--json"});
}

}  // namespace
}  // namespace dtg::test
