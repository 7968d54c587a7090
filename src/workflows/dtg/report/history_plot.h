// The gyro's history as a figure (`dtgcal history --plot FILE.svg`, and on the certificate): one
// panel per gyro parameter and per turn-on drift component, each result's value against the date
// it was stored with bars of +-U (U = 2u, the certificate's k); each start of the turn-on drift
// in its own colour (the seed's starts see different loads, so s1 and s2 are told apart); the
// specification's limits as dashed lines where given; one result marked (the result a
// certificate is about). Drawn by gnuplot's svg terminal, as the certificate's other figures.
#pragma once

#include <cstdint>
#include <map>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <utility>

namespace dtg::report {

// Parameter name -> (low, high) limits to draw.
using LimitLines = std::map<std::string, std::pair<double, double>>;

// `history` is dtg-gyro-history/1 (HistoryJson). Returns the SVG document. Throws dtg::Error
// (bad input, `report.plot`) when gnuplot fails or is missing.
std::string HistorySvg(const nlohmann::ordered_json& history, const std::string& title,
                       std::optional<std::int64_t> marked_result = std::nullopt,
                       const LimitLines& limits = {});

// Seconds since 1970 of a UTC time "YYYY-MM-DDTHH:MM:SSZ" (0 when it does not read).
long long EpochSeconds(const std::string& utc);

}  // namespace dtg::report
