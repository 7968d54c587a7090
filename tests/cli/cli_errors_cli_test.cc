// Every refusal of the command line in one voice (issue 27, item 5): CLI11's parse errors become
// "dtgcal: error: MESSAGE [ID]" with exit 2 and the nearest of the subcommand's own options; a file
// of the wrong kind is named as what it is; no error line is longer than 1 KiB, whatever the
// argument's length. The expected suggestions are edit-distance facts of the option names that
// `dtgcal COMMAND --help` lists, not the code's output.
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "shipped_paths.h"
#include "support/test_support.h"

namespace dtg::test {
namespace {

// One line on stderr, "dtgcal: error: ... [id]", exit 2, with every word of `words`.
void ExpectOneErrorLine(const std::vector<std::string>& args, const std::string& id,
                        const std::vector<std::string>& words) {
  const CommandResult r = RunDtgcal(args);
  std::string line;
  for (const std::string& a : args) line += a.substr(0, 60) + " ";
  EXPECT_EQ(r.exit_code, 2) << line << "\n" << r.err;
  EXPECT_EQ(r.err.rfind("dtgcal: error: ", 0), 0u) << line << "\n" << r.err;
  EXPECT_NE(r.err.find(" [" + id + "]\n"), std::string::npos) << line << "\n" << r.err;
  EXPECT_EQ(r.err.find('\n'), r.err.size() - 1) << "one line: " << line << "\n" << r.err;
  EXPECT_EQ(r.err.find("Run with --help"), std::string::npos) << line << "\n" << r.err;
  for (const std::string& w : words)
    EXPECT_NE(r.err.find(w), std::string::npos) << line << ": '" << w << "'\n" << r.err;
}

TEST(CliErrors, AnUnknownOptionGetsTheNearestOfItsSubcommand) {
  // --metod is one deletion from --method; solve has no other option within two edits.
  ExpectOneErrorLine({"solve", "--metod", "analytic"}, "cli.option",
                     {"solve has no option --metod", "did you mean --method?"});
  // history takes --gyro, --json, --plot: --jsn is one insertion from --json.
  ExpectOneErrorLine({"history", "a.db", "--gyro", "G", "--jsn", "h.json"}, "cli.option",
                     {"history has no option --jsn", "did you mean --json?"});
  // The suggestion is the subcommand's own: --gyro-seral is certify's --gyro-serial, while
  // report (no such option) suggests its --gyro only by a prefix it does not share.
  ExpectOneErrorLine({"certify", "--gyro-seral", "SN"}, "cli.option",
                     {"did you mean --gyro-serial?"});
  // A unit suffix left off: --sample-rate begins plan optimize's --sample-rate-hz only.
  ExpectOneErrorLine(
      {"plan", "optimize", "--lat", "55.75", "--sample-rate", "5"}, "cli.option",
      {"plan optimize has no option --sample-rate", "did you mean --sample-rate-hz?"});
  // Nothing near: no suggestion, but the help that lists them.
  const CommandResult far = RunDtgcal({"solve", "--zzzzzzzz"});
  EXPECT_EQ(far.exit_code, 2);
  EXPECT_EQ(far.err.find("did you mean"), std::string::npos) << far.err;
  EXPECT_NE(far.err.find("dtgcal solve --help"), std::string::npos) << far.err;
  // --opt=value: the option's name is matched, the value left out.
  ExpectOneErrorLine({"solve", "x.csv", "--lat", "55.75", "--metod=joint"}, "cli.option",
                     {"--metod (did you mean --method?)"});
}

TEST(CliErrors, ValuesCli11RefusesAreWordedAsOptions) {
  ExpectOneErrorLine({"solve", "x.csv", "--lat"}, "cli.option", {"--lat needs a value"});
  // analytc is one insertion from analytic, of the three choices.
  ExpectOneErrorLine(
      {"solve", "x.csv", "--lat", "55.75", "--method", "analytc"}, "cli.option",
      {"--method 'analytc' is not one of analytic, iterative, joint", "did you mean analytic?"});
  ExpectOneErrorLine({"run", "--seed", "abc"}, "cli.option",
                     {"--seed: 'abc' is not a whole number in [0, 2^64)"});
  ExpectOneErrorLine({"solve", "x.csv", "--lat", "55.75", "--tolerance", "small"}, "cli.option",
                     {"--tolerance 'small' is not a number"});
  // CLI11 alone would read -5 as 2^64 - 5 and 2^64 as 2^64 - 1.
  ExpectOneErrorLine({"run", "--seed", "-5"}, "cli.option",
                     {"--seed: '-5' is not a whole number in [0, 2^64)"});
  ExpectOneErrorLine({"run", "--seed", "18446744073709551616"}, "cli.option",
                     {"'18446744073709551616' is not a whole number in [0, 2^64)"});
  ExpectOneErrorLine({"export", "a.db", "--session", "s", "--batches", "many"}, "cli.option",
                     {"--batches 'many' is not a whole number"});
}

TEST(CliErrors, ArgumentsAndSubcommandsLeftOverOrMissing) {
  ExpectOneErrorLine({"sessions", "a.db", "b.db"}, "cli.usage",
                     {"unexpected argument 'b.db' to sessions"});
  ExpectOneErrorLine({"history"}, "cli.usage", {"ARCHIVE is required"});
  ExpectOneErrorLine({"passport"}, "cli.usage", {"passport needs a subcommand: estimate, list"});
  ExpectOneErrorLine({"--no-such-flag"}, "cli.usage", {"needs a subcommand"});
}

TEST(CliErrors, HelpAndVersionStillExitZero) {
  EXPECT_EQ(RunDtgcal({"solve", "--help"}).exit_code, 0);
  EXPECT_EQ(RunDtgcal({"--version"}).exit_code, 0);
  // --help wins over a typo after it, as CLI11 has it.
  EXPECT_EQ(RunDtgcal({"solve", "--help", "--metod"}).exit_code, 0);
}

TEST(CliErrors, ErrorLinesAreBoundedWhateverTheArgument) {
  // 100 KiB: within the kernel's limit of one argument (MAX_ARG_STRLEN, 128 KiB), a hundred
  // times the line's bound.
  const std::string huge(100 * 1024, 'x');
  for (const std::vector<std::string>& args :
       std::vector<std::vector<std::string>>{{"solve", "--" + huge},
                                             {"solve", "x.csv", "--lat", "55.75", "--method", huge},
                                             {"run", "--seed", huge},
                                             {"sessions", "a.db", huge},
                                             {huge},
                                             {"report", "a.db", "--session", huge, "--out", "d"},
                                             {"solve", huge, "--lat", "55.75"}}) {
    const CommandResult r = RunDtgcal(args);
    EXPECT_EQ(r.exit_code, 2) << args[0].substr(0, 20) << " " << args.size();
    EXPECT_EQ(r.err.rfind("dtgcal: error: ", 0), 0u) << r.err.substr(0, 200);
    EXPECT_LE(r.err.size(), 1025u)
        << args[0].substr(0, 20) << " " << args.size() << ": " << r.err.substr(0, 200);
  }
}

// The line of a YAML file's `format:` key, counted here.
std::string FormatLine(const std::string& path) {
  const std::string text = ReadFile(path);
  const std::size_t at = text.find("\nformat: ");
  int line = 2;
  for (std::size_t k = 0; k < at; ++k) line += text[k] == '\n';
  return std::to_string(line);
}

// A file of another kind given where one kind is read: the message says what it is and what the
// option takes, the option as typed.
TEST(CliErrors, AFileOfTheWrongKindIsNamedAsWhatItIs) {
  ScratchDir d;
  const std::string spec = test::kShippedSpec;
  const std::string plan = test::kShippedPlan;
  const std::string gyro = test::kShippedGyro;
  const std::string csv = test::kExampleCsv;
  const std::string passport = test::kExamplePassport;
  // A raw-samples file, as simulate writes it.
  ASSERT_EQ(RunDtgcal({"simulate", "--plan", plan, "--gyro", gyro, "--lat", "55.75", "--csv",
                       d.File("m.csv"), "--samples-out", d.File("raw.csv")})
                .exit_code,
            0);
  const std::string raw = d.File("raw.csv");
  d.Write("site.yaml", "latitude_deg: 55.75\n");
  const std::string site = d.File("site.yaml");
  struct Case {
    std::vector<std::string> args;
    std::string id, words;
  };
  const std::vector<Case> cases = {
      {{"solve", csv, "--lat", "55.75", "--passport", spec},
       "stand.format",
       spec + ":" + FormatLine(spec) +
           ":9: this is a dtg-gyro-spec/1 file; --passport takes dtg-stand-passport/1 or "
           "dtg-stand-kinematic/1"},
      {{"solve", csv, "--lat", "55.75", "--passport", plan},
       "stand.format",
       "this is a dtg-test-plan/1 file; --passport takes"},
      {{"solve", raw, "--lat", "55.75"},
       "csv.format",
       "this is a raw-samples CSV file (start, position, t_s, Jx_mA, Jy_mA); measurements takes "
       "dtg-measurements/1"},
      {{"solve", csv, "--lat", "55.75", "--spec", passport},
       "spec.format",
       "this is a dtg-stand-passport/1 file; --spec takes dtg-gyro-spec/1"},
      {{"solve", csv, "--site", plan},
       "site.format",
       "this is a dtg-test-plan/1 file; --site takes"},
      {{"simulate", "--plan", gyro, "--gyro", gyro, "--lat", "55.75", "--csv", d.File("o.csv")},
       "plan.format",
       "this is a gyro description (dtg-gyro/1); --plan takes dtg-test-plan/1"},
      {{"simulate", "--plan", plan, "--gyro", spec, "--lat", "55.75", "--csv", d.File("o.csv")},
       "gyro.format",
       "this is a dtg-gyro-spec/1 file; --gyro takes dtg-gyro/1"},
      {{"allan", csv},
       "samples.format",
       "this is a dtg-measurements/1 file; SAMPLES takes a raw-samples CSV"},
      {{"allan", raw, "--calibration", passport},
       "calibration.format",
       "this is a dtg-stand-passport/1 file; --calibration takes dtg-calibration/1"},
      {{"plan", plan, "--lat", "55.75", "--allan", spec},
       "allan.format",
       "this is a dtg-gyro-spec/1 file; --allan takes dtg-allan/1"},
      {{"study", "run", site, "--out", d.File("s")},
       "study.format",
       "this is a site file; STUDY.yaml takes dtg-study/1"},
      {{"run", "--archive", d.File("a.db"), "--lat", "55.75", "--plan", plan, "--stand-passport",
        site},
       "stand.format",
       "this is a site file; --stand-passport takes dtg-stand-passport/1 or dtg-stand-kinematic/1"},
  };
  for (const Case& c : cases) ExpectOneErrorLine(c.args, c.id, {c.words});
  // An archive named as a file of text: said to be one.
  ASSERT_EQ(
      RunDtgcal({"run", "--archive", d.File("a.db"), "--sim-model", "first-order", "--seed", "1"})
          .exit_code,
      0);
  ExpectOneErrorLine({"solve", d.File("a.db"), "--lat", "55.75"}, "csv.binary",
                     {"this is an SQLite database (a session archive?); measurements takes"});
}

}  // namespace
}  // namespace dtg::test
