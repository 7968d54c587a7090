#include "dtg/app/result_input.h"

#include <array>
#include <cctype>
#include <utility>

#include "dtg/calibration_json.h"
#include "dtg/error.h"
#include "dtg/json_util.h"

namespace dtg::app {

namespace {

// The format tags of docs/formats.md with what each file is.
constexpr std::array<std::pair<const char*, const char*>, 17> kKinds = {{
    {"dtg-calibration/1", "a calibration result"},
    {"dtg-measurements/1", "a measurements file"},
    {"dtg-stand-passport/1", "a stand passport"},
    {"dtg-stand-kinematic/1", "a kinematic stand truth"},
    {"dtg-test-plan/1", "a test plan"},
    {"dtg-gyro/1", "a gyro description"},
    {"dtg-sim-truth/1", "a simulation truth"},
    {"dtg-study/1", "a study"},
    {"dtg-study-summary/1", "a study summary"},
    {"dtg-study-shard/1", "a study shard"},
    {"dtg-plan-report/1", "a plan report"},
    {"dtg-certificate/1", "a calibration certificate"},
    {"dtg-gyro-spec/1", "a gyro specification"},
    {"dtg-gyro-history/1", "a gyro history"},
    {"dtg-allan/1", "an Allan analysis"},
    {"dtg-coefficients/1", "a compensation-coefficients document"},
    {"dtg-rates/1", "a compensated-rates file"},
}};

std::string KindOfTag(const std::string& tag) {
  for (const auto& [t, what] : kKinds)
    if (tag == t) return std::string(what) + " (" + t + ")";
  return "";
}

std::string Trim(const std::string& s) {
  std::size_t a = 0, b = s.size();
  while (a < b && std::isspace(static_cast<unsigned char>(s[a]))) ++a;
  while (b > a && std::isspace(static_cast<unsigned char>(s[b - 1]))) --b;
  return s.substr(a, b - a);
}

// The tag of a text document: `format: TAG` (YAML) or a first comment `# TAG` (CSV).
std::string TextTag(const std::string& text) {
  std::size_t at = 0;
  for (int lines = 0; at < text.size() && lines < 200; ++lines) {
    const std::size_t end = std::min(text.find('\n', at), text.size());
    const std::string line = Trim(text.substr(at, end - at));
    at = end + 1;
    if (line.rfind("format:", 0) == 0) return Trim(line.substr(7));
    if (line.rfind("#", 0) == 0) {
      const std::string tag = Trim(line.substr(1));
      if (!KindOfTag(tag).empty()) return tag;
      continue;
    }
    if (!line.empty()) {
      // A CSV header names its kind by its columns.
      if (line.find("t_s") != std::string::npos && line.find("Jx_mA") != std::string::npos &&
          line.find("position") != std::string::npos)
        return "raw-samples";
      if (line.find("theta_deg") != std::string::npos && line.find("Jx_mA") != std::string::npos)
        return "dtg-measurements/1";
    }
  }
  return "";
}

}  // namespace

std::string DescribeDtgDocument(const std::string& text) {
  const std::string trimmed = Trim(text.substr(0, 4096));
  if (!trimmed.empty() && trimmed.front() == '{') {
    // JSON: its "format" member, when it parses.
    try {
      const nlohmann::json j = nlohmann::json::parse(text);
      if (j.is_object() && j.contains("format") && j["format"].is_string())
        return KindOfTag(j["format"].get<std::string>());
    } catch (const nlohmann::json::exception&) {
    }
    return "";
  }
  const std::string tag = TextTag(text);
  if (tag == "raw-samples") return "a raw-samples file (start,position,t_s,Jx_mA,Jy_mA)";
  return KindOfTag(tag);
}

CalibrationResult ReadCalibrationResultFile(const std::string& path, const std::string& field) {
  const std::string text = ReadInputFile(path, kResultInput);
  const std::string kind = DescribeDtgDocument(text);
  if (!kind.empty() && kind.rfind("a calibration result", 0) != 0)
    ThrowBadField("calibration.not-a-result",
                  path + ": this is " + kind + ", not a calibration result; " +
                      RequestField(field) +
                      " takes a dtg-calibration/1 result (the JSON solve and certify write)",
                  {field, path, "dtg-calibration/1", "", {}});
  return CalibrationFromJson(ParseJsonText(text, path, "calibration"), path);
}

}  // namespace dtg::app
