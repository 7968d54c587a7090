// What a file is, by its content, for the readers that refuse it: a gyro specification given as a
// passport is named as what it is ("spec.yaml: this is a dtg-gyro-spec/1 file; --passport takes
// dtg-stand-passport/1 or dtg-stand-kinematic/1"), not only as what it is not. One sniffer for
// every reader (plans, gyro descriptions, passports, kinematic stands, specifications,
// measurements and raw-samples CSV, calibration results, studies, sites, Allan analyses).
#pragma once

#include <nlohmann/json.hpp>
#include <string>
#include <string_view>
#include <vector>

namespace dtg {

struct FileKind {
  // "dtg-gyro-spec/1" (a `format` value, quoted as an excerpt when it is not one of ours), or one
  // of the tags below for the files without a format key; empty: nothing tells.
  std::string tag;
  std::string noun;  // "a dtg-gyro-spec/1 file", "a site file", ...
  // Where the text says so (a YAML `format` value, a CSV header), from 1; 0: not known (JSON).
  int line = 0, column = 0;
};

// Tags of the files that carry no `format` key, told by their columns or keys.
inline constexpr const char* kMeasurementsTag = "dtg-measurements/1";  // CSV header
inline constexpr const char* kSamplesTag =
    "raw-samples";                               // CSV: start, position, t_s, Jx_mA, Jy_mA
inline constexpr const char* kSiteTag = "site";  // YAML with latitude_deg
inline constexpr const char* kGyroDescriptionTag = "dtg-gyro/1";  // its format key is optional
inline constexpr const char* kSqliteTag = "sqlite";               // a session archive, most likely

// The kind of `text`: SQLite by its header; a JSON object's "format" member (of the first element
// of an array: plan reports); a YAML `format:` key at the top level; a CSV by its header row; a
// site or a gyro description by their keys. Looks at the head of a CSV only, so it costs nothing
// beside reading.
FileKind SniffFileKind(std::string_view text);
// The same for a parsed JSON document.
FileKind JsonFileKind(const nlohmann::json& document);

// "dtg-stand-passport/1 or dtg-stand-kinematic/1", the tags as the message names them.
std::string KindList(const std::vector<std::string>& tags);

// "PATH[:LINE:COLUMN]: this is a dtg-gyro-spec/1 file; {@=PATH} takes dtg-stand-passport/1" (the
// place where the file says what it is, when known): the front end
// spells the reference as its option that named the file (dtg/error.h InputField).
std::string WrongKindMessage(const std::string& path, const FileKind& kind,
                             const std::vector<std::string>& accepted);

// Throws dtg::Error (bad input, `id`) with WrongKindMessage when `kind` is known and not one of
// `accepted`; returns otherwise (an unknown kind is the reader's to refuse in its own words).
void RefuseOtherKind(const std::string& id, const std::string& path, const FileKind& kind,
                     const std::vector<std::string>& accepted);
inline void RefuseOtherKind(const std::string& id, const std::string& path, std::string_view text,
                            const std::vector<std::string>& accepted) {
  RefuseOtherKind(id, path, SniffFileKind(text), accepted);
}

}  // namespace dtg
