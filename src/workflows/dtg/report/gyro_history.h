// Every calibration result of one gyro in an archive, oldest first (`dtgcal history`), with the
// trend test between consecutive certifications: a parameter whose change exceeds twice the
// combined standard uncertainty of the two results, |x2 - x1| > 2 sqrt(u1^2 + u2^2) (the two
// results independent; k = 2 as on the certificate), is flagged as a change of the gyro, not
// noise of the calibration.
//
// Turn-on to turn-on repeatability, as the seed's Table 2 reports it ("4 starts: mean, std"): every
// start of every result is one turn-on of the gyro, with its own drift w0 estimated. Over those
// starts the mean and the sample standard deviation (n - 1) of w0x and w0y, overall and per start
// id (the seed's w0x1, w0x2: the starts of position groups 1 and 2 see different loads); and over
// the results the mean and standard deviation of each gyro parameter (Table 2's K, Wn columns).
#pragma once

#include <array>
#include <cstdint>
#include <map>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "dtg/calibration.h"

namespace dtg::report {

struct HistoryEntry {
  std::string created_utc, session, method, passport;
  std::string plan, stand, backend;  // the session's plan name, stand serial and backend
  std::int64_t result_id = 0;
  std::optional<bool> consistent;                        // nullopt: untested
  ParameterEstimates parameters;                         // the stored result's first gyro's
  std::map<std::string, std::array<Estimate, 2>> drift;  // its start -> (w0x, w0y)
};

// Mean and sample standard deviation of one quantity over n values (sd: nullopt when n < 2).
struct SpreadLine {
  std::string name, unit;
  int n = 0;
  double mean = 0.0;
  std::optional<double> sd;
};

struct Repeatability {
  std::vector<SpreadLine> turn_on;  // w0x, w0y over every start
  std::vector<std::pair<std::string, std::vector<SpreadLine>>> by_start;  // start id -> w0x, w0y
  std::vector<SpreadLine> parameters;  // each gyro parameter over results
};

struct TrendFlag {
  std::string parameter;
  std::int64_t from_result = 0, to_result = 0;
  double change = 0.0, limit = 0.0;  // |change| > limit = 2 sqrt(u1^2 + u2^2)
};

struct GyroHistory {
  std::vector<HistoryEntry> entries;
  std::vector<TrendFlag> trend;
  Repeatability repeatability;
};

// Over the entries' values (a parameter held at its value, not fitted, is left out).
Repeatability RepeatabilityOf(const std::vector<HistoryEntry>& entries);

// Throws dtg::Error (bad input): `calibration.format` for a stored result that is
// not dtg-calibration/1 (dtg/calibration_json.h), `history.gyro` when the gyro has no result in the
// archive.
GyroHistory ReadGyroHistory(const std::string& archive, const std::string& gyro);

// Results a certificate compares with each other: the same plan, method and stand, and both from
// the simulator or both not (a protocol backend's stand serial tells the emulator from a stand).
bool Comparable(const HistoryEntry& a, const HistoryEntry& b);

// The entries of `history` comparable with its entry of `result_id`, with their trend test and
// repeatability; `left_out` receives how many were not (0 when the result is not among them).
GyroHistory ComparableHistory(const GyroHistory& history, std::int64_t result_id, int* left_out);

// The trend test over consecutive entries, for every gyro parameter with a sigma in both.
std::vector<TrendFlag> TrendTest(const std::vector<HistoryEntry>& entries);

// `dtg-gyro-history/1`: {"format", "gyro", "results": [...], "trend": [...], "repeatability"}.
nlohmann::ordered_json HistoryJson(const GyroHistory& history, const std::string& gyro);

}  // namespace dtg::report
