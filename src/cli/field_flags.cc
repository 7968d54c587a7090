#include "field_flags.h"

#include <map>
#include <utility>

namespace dtg::cli {

namespace {

// (command or "" for every command, field) -> how the command line spells it. Only the fields
// whose option is not "--" + the field's name with '-' for '_'; "field=value" where one value
// has an option of its own (a switch that turns a default off).
const std::map<std::pair<std::string, std::string>, std::string>& Exceptions() {
  static const std::map<std::pair<std::string, std::string>, std::string> table = {
      {{"", "lat_deg"}, "--lat"},
      {{"", "height_m"}, "--height"},
      {{"", "measurements"}, "measurements"},  // the positional argument
      {{"", "sessions"}, "--session"},
      {{"", "out"}, "--out"},
      {{"", "plans"}, "PLAN.yaml"},
      {{"", "samples"}, "SAMPLES"},
      {{"", "reply_timeout_s"}, "--reply-timeout"},
      {{"", "link_timeout_s"}, "--link-timeout"},
      {{"report", "archive"}, "ARCHIVE"},
      {{"history", "archive"}, "ARCHIVE"},
      {{"export", "archive"}, "ARCHIVE"},
      {{"sessions", "archive"}, "ARCHIVE"},
      {{"emulator", "address"}, "--tcp"},
      {{"plan", "scale"}, "--spec"},  // plan optimize: a specification's tolerances
      {{"study", "study"}, "STUDY.yaml"},
      {{"study", "dirs"}, "DIR"},
      {{"study", "shard_k"}, "--shard"},
      {{"study", "shard_n"}, "--shard"},
      {{"study", "plan"}, "the study's plan"},
      {{"study", "gyro"}, "the study's gyro"},
      {{"emulator", "sample_rate_hz"}, "--sample-rate"},
      {{"allan", "positions"}, "--position"},
      {{"export", "samples"}, "--samples"},
      {{"", "spec_file"}, "--spec"},
      {{"", "pdf=false"}, "--no-pdf"},
      {{"report", "out_dir"}, "--out"},
      {{"certify", "out_dir"}, "--report"},
      {{"coefficients", "result"}, "RESULT.json"},
      {{"apply", "result"}, "RESULT.json"},
      {{"apply", "samples"}, "SAMPLES.csv"},
      {{"apply", "measurements"}, "--measurements"},
      {{"", "lab_file"}, "--lab"},
      {{"approve", "archive"}, "ARCHIVE"},
      {{"approve", "out_dir"}, "--out"},
      {{"serve", "users_file"}, "--users"},
      {{"", "key_file"}, "--key"},
      {{"", "signature_file"}, "--signature"},
      {{"verify", "file"}, "FILE"},
      {{"", "conditions"}, "--condition"},
      {{"", "deviations"}, "--deviation"},
      {{"equipment", "archive"}, "ARCHIVE"},
      {{"archive", "buffer"}, "BUFFER"},
  };
  return table;
}

std::vector<std::pair<std::string, std::string>>& GivenValues() {
  static std::vector<std::pair<std::string, std::string>> given;
  return given;
}

}  // namespace

void RecordGivenValues(std::vector<std::pair<std::string, std::string>> option_values) {
  GivenValues() = std::move(option_values);
}

std::string FlagOf(const std::string& command, const FieldRef& ref) {
  if (ref.field.empty()) {  // dtg::InputField: the option that named the file ref.value
    for (const auto& [option, value] : GivenValues())
      if (value == ref.value) return option;
    return "the input";
  }
  const auto& table = Exceptions();
  if (!ref.value.empty()) {
    const std::string with_value = ref.field + "=" + ref.value;
    if (auto it = table.find({command, with_value}); it != table.end()) return it->second;
    if (auto any = table.find({"", with_value}); any != table.end()) return any->second;
  }
  std::string flag;
  if (auto it = table.find({command, ref.field}); it != table.end()) {
    flag = it->second;
  } else if (auto any = table.find({"", ref.field}); any != table.end()) {
    flag = any->second;
  } else {
    flag = "--" + ref.field;
    for (char& c : flag)
      if (c == '_') c = '-';
  }
  if (ref.value.empty() || ref.value == "true") return flag;
  if (ref.value == "false") return "without " + flag;  // a switch left off
  return flag + " " + ref.value;
}

std::string CliMessage(const std::string& command, const Error& error) {
  return error.Render([&](const FieldRef& ref) { return FlagOf(command, ref); });
}

}  // namespace dtg::cli
