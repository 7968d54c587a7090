// Study engine: reproducibility across threads and shards, and the physics it must show.
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <optional>

#include "dtg/error.h"
#include "dtg/study/plan_design.h"
#include "dtg/study/study_output.h"
#include "dtg/study/study_runner.h"
#include "dtg/study/study_spec.h"
#include "support/test_support.h"

namespace dtg::test {
namespace {

const std::string kData = std::string(DTG_SOURCE_DIR) + "/data/";

// A small study: 2 grid points x 40 trials, three methods.
std::string SmallStudy(const ScratchDir& dir) {
  dir.Write("s.yaml",
            "format: dtg-study/1\nname: small\nseed: 9\ntrials: 40\n"
            "plan: " +
                kData +
                "plans/eight-position.yaml\n"
                "gyro: " +
                kData +
                "gyros/table2.yaml\n"
                "latitude_deg: 55.75\nmethods: [analytic-ideal, analytic-passport, iterative]\n"
                "vary:\n  misalignment_deg: [0, 3]\n  adc_bits: [14]\n");
  return dir.File("s.yaml");
}

TEST(Study, SameRowsForAnyThreadCount) {
  ScratchDir dir;
  const study::StudySpec spec = study::ReadStudySpec(SmallStudy(dir));
  study::RunOptions one, many;
  one.threads = 1;
  many.threads = 2;
  const std::string a = study::FormatTrialsCsvRows(spec, study::RunTrials(spec, one));
  const std::string b = study::FormatTrialsCsvRows(spec, study::RunTrials(spec, many));
  EXPECT_EQ(a, b);
  EXPECT_EQ(std::count(a.begin(), a.end(), '\n'), 80 * 3);
}

TEST(Study, ShardedAndMergedEqualsSingleRunByteForByte) {
  ScratchDir dir;
  const std::string study = SmallStudy(dir);
  const CommandResult single =
      RunDtgcal({"study", "run", study, "--out", dir.File("single"), "--no-plots"});
  ASSERT_EQ(single.exit_code, 0) << single.err;
  std::vector<std::string> merge = {"study", "merge"};
  for (int k = 1; k <= 3; ++k) {
    const std::string out = dir.File("shard" + std::to_string(k));
    const CommandResult r = RunDtgcal({"study", "run", study, "--out", out, "--shard",
                                       std::to_string(k) + "/3", "--threads", "1", "--no-plots"});
    ASSERT_EQ(r.exit_code, 0) << r.err;
    merge.push_back(out);
  }
  // Shards in any order.
  std::swap(merge[2], merge[4]);
  merge.insert(merge.end(), {"--out", dir.File("merged"), "--no-plots"});
  const CommandResult m = RunDtgcal(merge);
  ASSERT_EQ(m.exit_code, 0) << m.err;
  for (const char* f : {"trials.csv", "summary.json", "shard.json"})
    EXPECT_EQ(ReadFile(dir.File("single/") + f), ReadFile(dir.File("merged/") + f)) << f;
  // A missing shard is refused.
  const CommandResult bad = RunDtgcal({"study", "merge", dir.File("shard1"), dir.File("shard3"),
                                       "--out", dir.File("bad"), "--no-plots"});
  EXPECT_EQ(bad.exit_code, 2);
  EXPECT_NE(bad.err.find("missing"), std::string::npos) << bad.err;
  EXPECT_FALSE(FileExists(dir.File("bad/summary.json")));
}

// Sets an environment variable for this scope (the dtgcal children inherit it).
class ScopedEnv {
 public:
  ScopedEnv(const char* name, const std::string& value) : name_(name) {
    if (const char* old = std::getenv(name)) old_ = old;
    ::setenv(name, value.c_str(), 1);
  }
  ~ScopedEnv() {
    if (old_) {
      ::setenv(name_, old_->c_str(), 1);
    } else {
      ::unsetenv(name_);
    }
  }

 private:
  const char* name_;
  std::optional<std::string> old_;
};

// The figure is part of the study's set (docs/studies.md): rendered in a private temporary
// directory that is gone afterwards, renamed in with the data; a run without a figure (gnuplot
// failing, --no-plots) leaves none of an earlier run beside its new data.
TEST(Study, TheFigureIsWrittenWithTheDataOrNotAtAll) {
  ScratchDir dir;
  const std::string study = SmallStudy(dir);
  const std::string tmp = dir.File("tmp");
  std::filesystem::create_directory(tmp);
  const ScopedEnv tmpdir("TMPDIR", tmp);
  const std::string out = dir.File("out");
  const CommandResult r = RunDtgcal({"study", "run", study, "--out", out});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const std::string svg = ReadFile(out + "/plot.svg"), png = ReadFile(out + "/plot.png");
  EXPECT_NE(svg.find("<svg"), std::string::npos);
  EXPECT_NE(svg.find("</svg>"), std::string::npos);  // whole
  EXPECT_EQ(png.substr(0, 8), std::string("\x89PNG\r\n\x1a\n", 8));
  EXPECT_FALSE(FileExists(out + "/plot.log"));
  EXPECT_TRUE(std::filesystem::is_empty(tmp)) << "the render directory was left in TMPDIR";
  for (const auto& e : std::filesystem::directory_iterator(out))
    EXPECT_EQ(e.path().filename().string().find(".tmp."), std::string::npos) << e.path();

  // A gnuplot that fails: a warning with its words, the data and script written, no figure.
  std::filesystem::create_directory(dir.File("bin"));
  dir.Write("bin/gnuplot", "#!/bin/sh\necho 'plot.gp line 3: broken terminal' >&2\nexit 3\n");
  std::filesystem::permissions(dir.File("bin/gnuplot"), std::filesystem::perms::owner_all);
  {
    const ScopedEnv path("PATH", dir.File("bin") + ":/usr/bin:/bin");
    const CommandResult f = RunDtgcal({"study", "run", study, "--out", out});
    ASSERT_EQ(f.exit_code, 0) << f.err;
    EXPECT_NE(f.err.find("broken terminal"), std::string::npos) << f.err;
  }
  EXPECT_FALSE(FileExists(out + "/plot.svg"));
  EXPECT_FALSE(FileExists(out + "/plot.png"));
  EXPECT_NE(ReadFile(out + "/plot.gp").find("set terminal svg"), std::string::npos);
  EXPECT_TRUE(FileExists(out + "/plot.dat"));
  EXPECT_TRUE(std::filesystem::is_empty(tmp));

  // Drawn again, then --no-plots: the earlier figure goes with the earlier data.
  ASSERT_EQ(RunDtgcal({"study", "run", study, "--out", out}).exit_code, 0);
  ASSERT_TRUE(FileExists(out + "/plot.svg"));
  ASSERT_EQ(RunDtgcal({"study", "run", study, "--out", out, "--no-plots"}).exit_code, 0);
  EXPECT_FALSE(FileExists(out + "/plot.svg"));
  EXPECT_FALSE(FileExists(out + "/plot.png"));
  EXPECT_TRUE(FileExists(out + "/trials.csv"));
}

// Ignoring misalignment biases K (error grows with it); the passport removes it; noise-level
// sigmas are honest (z2 ~ 1) for the methods that know the stand.
TEST(Study, MisalignmentBiasAndHonestSigmas) {
  ScratchDir dir;
  dir.Write("s.yaml",
            "format: dtg-study/1\nname: m\nseed: 3\ntrials: 300\n"
            "plan: " +
                kData +
                "plans/eight-position.yaml\n"
                "gyro: " +
                kData +
                "gyros/table2.yaml\n"
                "latitude_deg: 55.75\nmethods: [analytic-ideal, analytic-passport]\n"
                "vary:\n  misalignment_deg: [0, 5]\n  adc_bits: [14]\n");
  const study::StudySpec spec = study::ReadStudySpec(dir.File("s.yaml"));
  const std::string csv =
      study::TrialsCsvHeader(spec) + study::FormatTrialsCsvRows(spec, study::RunTrials(spec, {}));
  const nlohmann::json s = nlohmann::json::parse(study::SummarizeTrialsCsv(spec, csv));
  const auto& aligned = s["points"][0]["methods"];
  const auto& misaligned = s["points"][1]["methods"];
  const double noise_rms = aligned["analytic-passport"]["parameters"]["Kx"]["rms"];
  EXPECT_GT(misaligned["analytic-ideal"]["parameters"]["Kx"]["rms"].get<double>(), 10 * noise_rms);
  EXPECT_LT(misaligned["analytic-passport"]["parameters"]["Kx"]["rms"].get<double>(),
            1.3 * noise_rms);
  // 300 trials: the standard error of a mean of chi2(1) values is sqrt(2/300) = 0.08.
  for (const char* p : {"Kx", "Ky", "wgx", "wgy"})
    EXPECT_NEAR(misaligned["analytic-passport"]["parameters"][p]["z2"].get<double>(), 1.0, 0.35)
        << p;
}

TEST(Study, BadStudyFilesRefused) {
  ScratchDir dir;
  const std::string head = "format: dtg-study/1\ntrials: 10\nplan: " + kData +
                           "plans/eight-position.yaml\ngyro: " + kData +
                           "gyros/table2.yaml\nlatitude_deg: 55.75\n";
  const std::vector<std::pair<std::string, std::string>> cases = {
      {head + "methods: [magic]\n", "s.yaml:6:11: unknown method 'magic'"},
      {head + "methods: [iterative]\nvary:\n  wobble_deg: [1]\n", "s.yaml:8:3: unknown axis"},
      {head + "methods: [iterative]\nvary:\n  adc_bits: [10.5]\n", "adc_bits = 10.5"},
      {head + "methods: [iterative]\nvary:\n  misalignment_deg: [x]\n", "s.yaml:8:22"},
      {"format: dtg-study/1\ntrials: [\n", "s.yaml:"},
      {head, "'methods' is required"},
  };
  for (const auto& [text, expect] : cases) {
    dir.Write("s.yaml", text);
    const CommandResult r = RunDtgcal({"study", "run", dir.File("s.yaml"), "--out", dir.File("o")});
    EXPECT_EQ(r.exit_code, 2) << text;
    EXPECT_NE(r.err.find(expect), std::string::npos) << r.err;
    EXPECT_FALSE(FileExists(dir.File("o")));
  }
  dir.Write("s.yaml", head + "methods: [iterative]\n");
  EXPECT_EQ(
      RunDtgcal({"study", "run", dir.File("s.yaml"), "--out", dir.File("o"), "--shard", "4/3"})
          .exit_code,
      2);
  // The run request's check: the field's id, worded with the option that fills it.
  const CommandResult t =
      RunDtgcal({"study", "run", dir.File("s.yaml"), "--out", dir.File("o"), "--threads", "-1"});
  EXPECT_EQ(t.exit_code, 2);
  EXPECT_NE(t.err.find("[request.threads]"), std::string::npos) << t.err;
  EXPECT_NE(t.err.find("--threads=-1 is outside [0, 1024]"), std::string::npos) << t.err;
  EXPECT_FALSE(FileExists(dir.File("o")));
}

// The study's and plan design's options refuse a value out of range with the request field's id
// and facts, naming no command-line option; the defaults are valid.
TEST(StudyOptions, RunOptionsAndPlanDesignOptionsValidate) {
  EXPECT_NO_THROW(study::RunOptions{}.Validate());
  EXPECT_NO_THROW(study::PlanDesignOptions{}.Validate());
  auto refused = [](const auto& options, const std::string& id, const std::string& field) {
    try {
      options.Validate();
      ADD_FAILURE() << "no error, expected " << id;
    } catch (const Error& e) {
      EXPECT_EQ(e.id(), id) << e.what();
      EXPECT_EQ(e.facts().field, field) << e.what();
      EXPECT_EQ(std::string(e.what()).find("--"), std::string::npos) << e.what();
    }
  };
  study::RunOptions run;
  run.threads = 2000;
  refused(run, "request.threads", "threads");
  run = study::RunOptions{};
  run.first_trial = 5;
  run.last_trial = 4;
  refused(run, "study.range", "");
  study::PlanDesignOptions design;
  design.sigma_current_mA = -1.0;
  refused(design, "request.sigma_current_mA", "sigma_current_mA");
  design = study::PlanDesignOptions{};
  design.level_prior_arcsec = 0.0;
  refused(design, "request.prior", "level_prior_arcsec");
  design = study::PlanDesignOptions{};
  design.stand_model = StandModel::kKinematic;
  refused(design, "request.stand_model", "stand_model");
  design.estimate_passport = true;  // the kinematic bound is the closed form's (dtg_app)
  EXPECT_NO_THROW(design.Validate());
}

}  // namespace
}  // namespace dtg::test
