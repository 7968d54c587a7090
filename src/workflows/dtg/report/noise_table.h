// The certificate's noise table (Annex F, below the Allan figure): per axis the pooled Allan curve
// of the session's series (dtg/allan/pooled_series.h) read as the IEEE 952 terms in the units
// datasheets compare (dtg/allan/datasheet_units.h): angle random walk in deg/sqrt(h) and
// rad/s/sqrt(Hz), bias instability in deg/h, rate random walk in deg/h/sqrt(h) and
// rad/s^2/sqrt(Hz), each with its 68.3 % interval, "<=" for a bound; and Bartlett's p that the
// series are one process. Curves in mA (a result without K) have no rate units: no table.
#pragma once

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "dtg/allan/allan_series.h"

namespace dtg::report {

// The certificate JSON's `allan_noise`: the pools as dtg-allan/1 writes them (its `pooled`).
nlohmann::ordered_json CertificateNoiseJson(const std::vector<allan::AllanSeries>& series);

// The table of `allan_noise`'s pools in deg/h; empty when there is none.
std::string NoiseTableHtml(const nlohmann::ordered_json& allan_noise);

}  // namespace dtg::report
