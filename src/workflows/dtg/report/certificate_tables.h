// The certificate page's tables of numbers (certificate_html.cc assembles the page): the results
// with u and U as GUM rounds them (expanded_uncertainty.h), the uncertainty budget as its own
// table, the correlations, the consistency test, the history of comparable results. Each row is
// one <tr> the print keeps whole (CSS break-inside: avoid), each table's head repeats on a new
// page.
#pragma once

#include <array>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

namespace dtg::report {

// `text` with & < > " ' replaced by entities.
std::string HtmlEscape(const std::string& text);

// A JSON value for reading: null "-", text escaped, numbers with 6 significant digits.
std::string HtmlText(const nlohmann::ordered_json& j);

// A <table> of label/value rows; `rows` holds (label, HTML, id of the value cell or "").
std::string MetaTable(const std::vector<std::array<std::string, 3>>& rows,
                      const std::string& id = "");

// The results: the gyro parameters (with_start false) or each start's turn-on drift.
std::string ResultTable(const nlohmann::ordered_json& lines, bool with_start, bool with_spec,
                        const std::string& id);

// The budget of every parameter and turn-on drift: one row each, one column per source (standard
// uncertainties, two significant digits), then the combined u. Empty when no line has a budget.
std::string BudgetTable(const nlohmann::ordered_json& parameters,
                        const nlohmann::ordered_json& drift, bool ideal_stand);

// The covariance as correlation coefficients, two decimals, no "-0.00".
std::string CorrelationTable(const nlohmann::ordered_json& covariance);

// The history of comparable results: its scope, the figure, the repeatability table.
std::string HistorySection(const nlohmann::ordered_json& history, const std::string& svg);

// A decision's CSS class: its name with '-' for ' ' ("CONDITIONAL-PASS").
std::string DecisionClass(const std::string& decision);

// `x` with two decimals; a value that rounds to zero has no sign.
std::string TwoDecimals(double x);

}  // namespace dtg::report
