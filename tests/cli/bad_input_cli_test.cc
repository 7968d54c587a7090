// Every input kind of dtgcal with every class of bad file (issue 14): a directory, /dev/zero, a
// FIFO without a writer, an empty file, NUL bytes, invalid UTF-8, a number beyond a double
// (1e400), a key given twice and a physically absurd value. Each must exit 2 with a message that
// names the file, never 1 or a crash, and never hang or read /dev/zero into memory.
#include <gtest/gtest.h>
#include <sys/stat.h>

#include <functional>
#include <string>
#include <vector>

#include "shipped_paths.h"
#include "support/test_support.h"

namespace dtg {
namespace {

using test::ReadFile;
using test::RunDtgcal;
using test::ScratchDir;

const std::string& kCsv = test::kExampleCsv;
const std::string& kPassport = test::kExamplePassport;
const std::string& kPlan = test::kShippedPlan;
const std::string& kGyro = test::kShippedGyro;

// `text` with the first `from` replaced by `to`; fails the test when `from` is not there, so
// that a variant cannot silently equal the valid document.
std::string Replace(std::string text, const std::string& from, const std::string& to) {
  const std::size_t at = text.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  if (at != std::string::npos) text.replace(at, from.size(), to);
  return text;
}

struct InputKind {
  std::string name;  // also the file name in the scratch directory
  std::string valid;
  // Variants of `valid`: a number beyond a double, a key given twice, a physically absurd
  // value, a name with invalid UTF-8.
  std::string huge, duplicate, absurd, bad_utf8;
  // The command line that reads `path` as this kind of input, writing into `d`.
  std::function<std::vector<std::string>(const ScratchDir& d, const std::string& path)> args;
};

std::vector<InputKind> Kinds() {
  const std::string csv = ReadFile(kCsv);
  const std::string passport = ReadFile(kPassport);
  const std::string plan = ReadFile(kPlan);
  const std::string gyro = ReadFile(kGyro);
  const std::string site = "name: Moscow\nlatitude_deg: 55.75\nheight_m: 150\n";
  const std::string study = "format: dtg-study/1\nname: tiny\ntrials: 1\nplan: " + kPlan +
                            "\ngyro: " + kGyro +
                            "\nlatitude_deg: 55.75\nheight_m: 150\nmethods: [analytic-ideal]\n"
                            "vary:\n  noise_current_sigma_mA: [0.01]\n";
  std::vector<InputKind> k;
  k.push_back({"meas.csv", csv, Replace(csv, "0.012171818141753128", "1e400"),
               Replace(csv, "start,position,", "start,position,start,"),
               Replace(csv, ",0.0002,", ",1e308,"),
               Replace(csv, "s1,1A,",
                       "s1,1\xff\xfe"
                       "A,"),
               [](const ScratchDir&, const std::string& p) {
                 return std::vector<std::string>{"solve", p, "--lat", "55.75"};
               }});
  k.push_back(
      {"passport.json", passport, Replace(passport, "10.75", "1e400"),
       Replace(passport, "\"alpha_deg\": 0,", "\"alpha_deg\": 0, \"alpha_deg\": 1,"),
       Replace(passport, "\"alpha_deg\": 0,", "\"alpha_deg\": 0, \"sigma_alpha_deg\": 1e308,"),
       Replace(passport, "seed-table3", "seed\xc3\x28table3"),
       [](const ScratchDir&, const std::string& p) {
         return std::vector<std::string>{"solve", kCsv, "--lat", "55.75", "--passport", p};
       }});
  k.push_back({"plan.yaml", plan, Replace(plan, "dwell_s: 60 ", "dwell_s: 1e400 "),
               Replace(plan, "dwell_s: 60 ", "dwell_s: 60\ndwell_s: 61 "),
               Replace(plan, "dwell_s: 60 ", "dwell_s: 1e-300 "),
               Replace(plan, "name: eight-position", "name: eight\xed\xa0\x80position"),
               [](const ScratchDir& d, const std::string& p) {
                 return std::vector<std::string>{
                     "simulate", "--plan", p,       "--gyro",         kGyro, "--lat", "55.75",
                     "--level",  "means",  "--csv", d.File("out.csv")};
               }});
  k.push_back(
      {"gyro.yaml", gyro, Replace(gyro, "wgx: 2.050", "wgx: 1e400"),
       Replace(gyro, "wgx: 2.050", "wgx: 2.050\nwgx: 2.051"),
       Replace(gyro, "lock_repeatability_arcsec: 30", "lock_repeatability_arcsec: 1e308"),
       Replace(gyro, "id: GVK6-T2", "id: GVK6\xff"), [](const ScratchDir& d, const std::string& p) {
         return std::vector<std::string>{"simulate",       "--plan", kPlan,     "--gyro", p,
                                         "--lat",          "55.75",  "--level", "means",  "--csv",
                                         d.File("out.csv")};
       }});
  k.push_back({"site.yaml", site, Replace(site, "height_m: 150", "height_m: 1e400"),
               Replace(site, "height_m: 150", "height_m: 150\nheight_m: 151"),
               Replace(site, "height_m: 150", "height_m: 1e9"),
               Replace(site, "name: Moscow", "name: Mosc\x80w"),
               [](const ScratchDir&, const std::string& p) {
                 return std::vector<std::string>{"solve", kCsv, "--site", p};
               }});
  k.push_back({"study.yaml", study, Replace(study, "trials: 1", "trials: 1e400"),
               Replace(study, "trials: 1", "trials: 1\ntrials: 2"),
               Replace(study, "[0.01]", "[1e308]"), Replace(study, "name: tiny", "name: ti\xf8ny"),
               [](const ScratchDir& d, const std::string& p) {
                 return std::vector<std::string>{
                     "study", "run", p, "--out", d.File("o"), "--no-plots", "--no-sigmas"};
               }});
  return k;
}

// Exit 2 and a message naming `path` (and never "unexpected": an exception nobody mapped).
void ExpectRefused(const InputKind& kind, const ScratchDir& d, const std::string& path,
                   const std::string& what) {
  const test::CommandResult r = RunDtgcal(kind.args(d, path));
  EXPECT_EQ(r.exit_code, 2) << kind.name << ", " << what << ": " << r.err;
  EXPECT_NE(r.err.find(path), std::string::npos) << kind.name << ", " << what << ": " << r.err;
  EXPECT_EQ(r.err.find("unexpected"), std::string::npos) << kind.name << ", " << what;
}

TEST(BadInput, TheValidDocumentsAreAccepted) {
  // Without this the refusals below could come from a wrong command line.
  for (const InputKind& kind : Kinds()) {
    ScratchDir d;
    d.Write(kind.name, kind.valid);
    const test::CommandResult r = RunDtgcal(kind.args(d, d.File(kind.name)));
    EXPECT_EQ(r.exit_code, 0) << kind.name << ": " << r.err;
  }
}

TEST(BadInput, EveryKindRefusesEveryClassOfBadFile) {
  for (const InputKind& kind : Kinds()) {
    ScratchDir d;
    ExpectRefused(kind, d, d.path(), "a directory");
    ExpectRefused(kind, d, "/dev/zero", "/dev/zero");
    const std::string fifo = d.File("fifo");
    ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
    ExpectRefused(kind, d, fifo, "a FIFO without a writer");
    const struct {
      const char* what;
      std::string text;
    } files[] = {
        {"empty", ""},
        {"NUL bytes", kind.valid.substr(0, 40) + std::string(3, '\0') + kind.valid.substr(40)},
        {"invalid UTF-8", kind.bad_utf8},
        {"1e400", kind.huge},
        {"a duplicate key", kind.duplicate},
        {"an absurd value", kind.absurd}};
    for (const auto& f : files) {
      ASSERT_NE(f.text, kind.valid) << kind.name << ", " << f.what;
      d.Write(kind.name, f.text);
      ExpectRefused(kind, d, d.File(kind.name), f.what);
    }
  }
}

TEST(BadInput, ErrorsInAFileGiveLineAndColumn) {
  const std::vector<InputKind> kinds = Kinds();
  struct Case {
    std::size_t kind;
    std::string InputKind::*variant;
    std::string where;  // ":line:" of the fault, counted in the documents above
  };
  // 1e400 in the passport is on line 8 (gamma_deg of 1A); the plan's second dwell_s on line 9;
  // the gyro's second wgx on line 13; the site's second height_m on line 4; the CSV's invalid
  // UTF-8 on line 5.
  const Case cases[] = {{1, &InputKind::huge, ":8:"},
                        {2, &InputKind::duplicate, ":9:"},
                        {3, &InputKind::duplicate, ":13:"},
                        {4, &InputKind::duplicate, ":4:"},
                        {0, &InputKind::bad_utf8, ":5:"}};
  for (const Case& c : cases) {
    const InputKind& kind = kinds[c.kind];
    ScratchDir d;
    d.Write(kind.name, kind.*c.variant);
    const test::CommandResult r = RunDtgcal(kind.args(d, d.File(kind.name)));
    EXPECT_EQ(r.exit_code, 2) << kind.name;
    EXPECT_NE(r.err.find(d.File(kind.name) + c.where), std::string::npos)
        << kind.name << ": " << r.err;
  }
}

TEST(BadInput, AHugeFlowMappingIsRefusedBeforeYamlCppBuildsIt) {
  ScratchDir d;
  std::string plan = "format: dtg-test-plan/1\nx: {";
  for (int i = 0; i < 30000; ++i) plan += "k" + std::to_string(i) + ": 1, ";
  plan += "}\n";  // ~330 kB: under the size limit, over the node limit
  d.Write("plan.yaml", plan);
  const test::CommandResult r =
      RunDtgcal({"plan", d.File("plan.yaml"), "--lat", "55.75", "--sigma-current-mA", "0.01"});
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_NE(r.err.find("plan.too-complex"), std::string::npos) << r.err;
  std::string deep = "format: dtg-test-plan/1\nx: " + std::string(10, '[') + std::string(10, ']');
  d.Write("deep.yaml", deep + "\n");
  const test::CommandResult n =
      RunDtgcal({"plan", d.File("deep.yaml"), "--lat", "55.75", "--sigma-current-mA", "0.01"});
  EXPECT_EQ(n.exit_code, 2) << n.err;
  EXPECT_NE(n.err.find(d.File("deep.yaml") + ":2:"), std::string::npos) << n.err;
}

TEST(BadInput, AFileOverTheSizeLimitIsRefusedByItsSize) {
  ScratchDir d;
  // 1 MiB + 1 of comment lines: valid YAML, but more than a plan may be.
  std::string big = "format: dtg-test-plan/1\n";
  while (big.size() <= (1u << 20)) big += "# " + std::string(76, 'x') + "\n";
  d.Write("big.yaml", big);
  const test::CommandResult r = RunDtgcal({"simulate", "--plan", d.File("big.yaml"), "--gyro",
                                           kGyro, "--lat", "55.75", "--csv", d.File("o.csv")});
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_NE(r.err.find("plan.too-large"), std::string::npos) << r.err;
}

}  // namespace
}  // namespace dtg
