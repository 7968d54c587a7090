// The gyro's history as a figure (`dtgcal history --plot FILE.svg`, and on the certificate): one
// panel per gyro parameter and per turn-on drift component, each result's value against its
// result id with bars of +-U (U = 2u, the certificate's k), and one result marked (the result a
// certificate is about). Drawn by gnuplot's svg terminal, as the certificate's other figures.
#pragma once

#include <cstdint>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>

namespace dtg::report {

// `history` is dtg-gyro-history/1 (HistoryJson). Returns the SVG document. Throws dtg::Error
// (bad input, `report.plot`) when gnuplot fails or is missing.
std::string HistorySvg(const nlohmann::ordered_json& history, const std::string& title,
                       std::optional<std::int64_t> marked_result = std::nullopt);

}  // namespace dtg::report
