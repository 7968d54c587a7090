#include "dtg/study/study_output.h"

#include <fmt/format.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>

#include "dtg/error.h"
#include "dtg/json_util.h"
#include "dtg/output_set.h"
#include "dtg/study/study_plots.h"
#include "dtg/text_number.h"

namespace dtg::study {

namespace fs = std::filesystem;

namespace {

std::string ReadAll(const std::string& path) {
  return ReadInputFile(path, InputKind{"study.merge", "trials file", 256 * kMiB});
}

std::vector<std::string> SplitComma(const std::string& line) {
  std::vector<std::string> f;
  size_t start = 0;
  while (true) {
    const size_t c = line.find(',', start);
    f.push_back(line.substr(start, c == std::string::npos ? std::string::npos : c - start));
    if (c == std::string::npos) break;
    start = c + 1;
  }
  return f;
}

struct Accumulator {
  long n = 0, failures = 0, rho_below_1 = 0;
  double iterations = 0, spectral_radius = 0;
  ScoredValues sum{}, sum_sq{}, sigma_sum{}, z2_sum{};
  std::array<long, kSeedParameterCount> sigma_n{};
};

}  // namespace

std::string StudyHash(const StudySpec& spec) {
  std::uint64_t h = 0xcbf29ce484222325ull;
  for (const std::string& text : {spec.text, ReadAll(spec.plan_path), ReadAll(spec.gyro_path)})
    for (unsigned char c : text) {
      h ^= c;
      h *= 0x100000001b3ull;
    }
  return fmt::format("{:016x}", h);
}

std::string TrialsCsvHeader(const StudySpec& spec) {
  std::string h = "trial,point";
  for (const std::string& a : spec.axes) h += "," + a;
  h += ",method,status,iterations,spectral_radius";
  for (const char* p : kScoredParameters) h += fmt::format(",err_{0},sigma_{0}", p);
  return h + "\n";
}

std::string FormatTrialsCsvRows(const StudySpec& spec, const std::vector<TrialRow>& rows) {
  const std::vector<GridPoint> grid = spec.Grid();
  std::string out;
  for (const TrialRow& r : rows) {
    std::string prefix = fmt::format("{},{}", r.trial, r.point);
    for (const std::string& a : spec.axes) prefix += "," + FormatDouble(grid[r.point].values.at(a));
    for (size_t m = 0; m < r.methods.size(); ++m) {
      const MethodOutcome& o = r.methods[m];
      out += prefix + "," + MethodName(spec.methods[m]) + "," + o.status + "," +
             std::to_string(o.iterations) + "," + FormatDouble(o.spectral_radius);
      const bool ok = o.status == "ok" || o.status == "unobservable";
      for (std::size_t k = 0; k < kSeedParameterCount; ++k) {
        out += "," + (ok ? FormatDouble(o.error[k]) : std::string());
        out += "," + (ok && o.sigma[k] ? FormatDouble(*o.sigma[k]) : std::string());
      }
      out += "\n";
    }
  }
  return out;
}

std::string SummarizeTrialsCsv(const StudySpec& spec, const std::string& csv_text) {
  const std::vector<GridPoint> grid = spec.Grid();
  std::map<std::pair<int, std::string>, Accumulator> acc;
  std::istringstream in(csv_text);
  std::string line;
  std::getline(in, line);  // header
  const size_t base = 2 + spec.axes.size();
  while (std::getline(in, line)) {
    if (line.empty()) continue;
    const std::vector<std::string> f = SplitComma(line);
    if (f.size() != base + 4 + 16) ThrowBadInput("study.csv", "trials.csv: malformed row: " + line);
    const int point = std::stoi(f[1]);
    Accumulator& a = acc[{point, f[base]}];
    ++a.n;
    const std::string& status = f[base + 1];
    a.iterations += std::stod(f[base + 2]);
    const double rho = std::stod(f[base + 3]);
    a.spectral_radius += rho;
    if (rho < 1.0) ++a.rho_below_1;
    if (status != "ok" && status != "unobservable") {
      ++a.failures;
      continue;
    }
    for (std::size_t k = 0; k < kSeedParameterCount; ++k) {
      const double e = std::stod(f[base + 4 + 2 * k]);
      a.sum[k] += e;
      a.sum_sq[k] += e * e;
      const std::string& s = f[base + 5 + 2 * k];
      if (!s.empty()) {
        const double sigma = std::stod(s);
        a.sigma_sum[k] += sigma;
        if (sigma > 0) a.z2_sum[k] += (e / sigma) * (e / sigma);
        ++a.sigma_n[k];
      }
    }
  }
  nlohmann::ordered_json j;
  j["format"] = "dtg-study-summary/1";
  j["study"] = spec.name;
  j["hash"] = StudyHash(spec);
  j["trials_per_point"] = spec.trials_per_point;
  j["points"] = nlohmann::ordered_json::array();
  for (size_t p = 0; p < grid.size(); ++p) {
    nlohmann::ordered_json pj;
    pj["point"] = p;
    for (const std::string& axis : spec.axes) pj["values"][axis] = grid[p].values.at(axis);
    for (Method m : spec.methods) {
      const auto it = acc.find({static_cast<int>(p), MethodName(m)});
      if (it == acc.end()) continue;
      const Accumulator& a = it->second;
      nlohmann::ordered_json mj;
      mj["n"] = a.n;
      mj["failures"] = a.failures;
      mj["failure_rate"] = a.n ? static_cast<double>(a.failures) / a.n : 0.0;
      mj["convergence_rate"] = a.n ? 1.0 - static_cast<double>(a.failures) / a.n : 0.0;
      mj["predicted_convergence_rate"] = a.n ? static_cast<double>(a.rho_below_1) / a.n : 0.0;
      mj["mean_iterations"] = a.n ? a.iterations / a.n : 0.0;
      mj["mean_spectral_radius"] = a.n ? a.spectral_radius / a.n : 0.0;
      const long ok = a.n - a.failures;
      for (std::size_t k = 0; k < kSeedParameterCount; ++k) {
        nlohmann::ordered_json q;
        if (ok > 0) {
          const double mean = a.sum[k] / ok;
          q["bias"] = mean;
          q["scatter"] =
              ok > 1 ? std::sqrt(std::max(0.0, (a.sum_sq[k] - ok * mean * mean) / (ok - 1))) : 0.0;
          q["rms"] = std::sqrt(a.sum_sq[k] / ok);
        }
        if (a.sigma_n[k] > 0) {
          q["mean_sigma"] = a.sigma_sum[k] / a.sigma_n[k];
          q["z2"] = a.z2_sum[k] / a.sigma_n[k];
        }
        mj["parameters"][kScoredParameters[k]] = q;
      }
      pj["methods"][MethodName(m)] = mj;
    }
    j["points"].push_back(pj);
  }
  return j.dump(2) + "\n";
}

PlotStatus WriteStudyOutput(const std::string& dir, const StudySpec& spec, long first, long last,
                            const std::string& csv_text, bool plots) {
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec) ThrowBadInput("study.out", dir + ": cannot create output directory: " + ec.message());
  const std::string summary = SummarizeTrialsCsv(spec, csv_text);
  nlohmann::ordered_json shard;
  shard["format"] = "dtg-study-shard/1";
  shard["study_file"] = fs::absolute(spec.source).lexically_normal().string();
  shard["hash"] = StudyHash(spec);
  shard["first_trial"] = first;
  shard["last_trial"] = last;
  shard["total_trials"] = spec.TotalTrials();
  // One set: the files are renamed together, so that a failure or a signal leaves a directory
  // with all of them or none (a shard.json never beside a stale trials.csv).
  OutputSet files;
  files.Add(dir + "/trials.csv", csv_text);
  files.Add(dir + "/summary.json", summary);
  files.Add(dir + "/shard.json", shard.dump(2) + "\n");
  const PlotStatus staged = plots ? StageStudyPlot(dir, spec, nlohmann::json::parse(summary), files)
                                  : PlotStatus{false, "plots not requested"};
  files.Commit();
  if (!staged.rendered) RemoveStaleStudyFigure(dir);
  return staged;
}

PlotStatus MergeStudyOutputs(const std::vector<std::string>& dirs, const std::string& out_dir,
                             bool plots) {
  if (dirs.empty()) ThrowBadInput("study.merge", "no directories to merge");
  struct Part {
    long first, last;
    std::string dir;
  };
  std::vector<Part> parts;
  std::string study_file, hash;
  long total = -1;
  for (const std::string& d : dirs) {
    const nlohmann::json s = ReadJsonFile(d + "/shard.json", "study.merge");
    if (!s.is_object() || s.value("format", "") != "dtg-study-shard/1")
      ThrowBadInput("study.merge", d + "/shard.json: not a dtg-study-shard/1 file");
    if (hash.empty()) {
      hash = s["hash"];
      study_file = s["study_file"];
      total = s["total_trials"];
    } else if (s["hash"] != hash) {
      ThrowBadInput("study.merge", d +
                                       ": belongs to another study (or the study, plan or gyro "
                                       "file changed) than " +
                                       dirs.front());
    }
    parts.push_back({s["first_trial"].get<long>(), s["last_trial"].get<long>(), d});
  }
  std::sort(parts.begin(), parts.end(),
            [](const Part& a, const Part& b) { return a.first < b.first; });
  long next = 0;
  for (const Part& p : parts) {
    if (p.first != next)
      ThrowBadInput("study.merge",
                    fmt::format("{}: trials {}..{} but {} expected next: shards {}", p.dir, p.first,
                                p.last, next, p.first < next ? "overlap" : "are missing"));
    next = p.last;
  }
  if (next != total)
    ThrowBadInput("study.merge",
                  fmt::format("trials {}..{} of {} are missing", next, total, total));
  const StudySpec spec = ReadStudySpec(study_file);
  if (StudyHash(spec) != hash)
    ThrowBadInput("study.merge",
                  study_file + ": the study, plan or gyro file changed since the run");
  std::string csv = TrialsCsvHeader(spec);
  for (const Part& p : parts) {
    const std::string text = ReadAll(p.dir + "/trials.csv");
    const size_t nl = text.find('\n');
    if (nl == std::string::npos || text.substr(0, nl + 1) != TrialsCsvHeader(spec))
      ThrowBadInput("study.merge", p.dir + "/trials.csv: header does not match the study");
    csv += text.substr(nl + 1);
  }
  return WriteStudyOutput(out_dir, spec, 0, total, csv, plots);
}

}  // namespace dtg::study
