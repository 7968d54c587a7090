// The `history` workflow: every calibration result of one gyro in an archive, oldest first, with
// the trend test and the turn-on repeatability (gyro_history.h), written as dtg-gyro-history/1 and
// drawn (history_plot.h) when asked. The CLI fills a HistoryRequest from its options and prints
// the table.
#pragma once

#include <nlohmann/json.hpp>
#include <string>

#include "dtg/report/gyro_history.h"

namespace dtg::report {

// Request fields (dtg/error.h): archive, gyro, json, plot.
struct HistoryRequest {
  std::string archive;  // session archive (read-only)
  std::string gyro;     // the gyro's serial, as its sessions record it
  std::string json;     // write dtg-gyro-history/1 here (empty: not written)
  std::string plot;     // draw the history here as SVG (empty: not drawn)
  // Throws dtg::Error (bad input, request.<field>): archive and gyro given, no output is the
  // archive or the other output. History calls it first.
  void Validate() const;
};

struct HistoryOutcome {
  GyroHistory history;
  nlohmann::ordered_json json;  // dtg-gyro-history/1, also when not written
};

// Reads the history and writes both outputs or neither (each formatted before the first is
// written). Throws dtg::Error as Validate, ReadGyroHistory and HistorySvg do.
HistoryOutcome History(const HistoryRequest& request);

}  // namespace dtg::report
