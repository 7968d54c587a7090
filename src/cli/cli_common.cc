#include "cli_common.h"

#include <algorithm>

#include "dtg/error.h"

namespace dtg::cli {

std::vector<RegisteredCommand>& CommandRegistry() {
  static std::vector<RegisteredCommand> registry;
  return registry;
}

namespace {

// Levenshtein distance, by one row of the dynamic programme.
std::size_t EditDistance(const std::string& a, const std::string& b) {
  std::vector<std::size_t> row(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) row[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    std::size_t diagonal = row[0];
    row[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const std::size_t up = row[j];
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, diagonal + (a[i - 1] != b[j - 1])});
      diagonal = up;
    }
  }
  return row[b.size()];
}

}  // namespace

std::string NearestName(const std::string& word, const std::vector<std::string>& names) {
  std::string best;
  std::size_t best_distance = 3;  // suggest within two edits only
  for (const std::string& n : names) {
    const std::size_t d = EditDistance(word, n);
    if (d < best_distance) {
      best_distance = d;
      best = n;
    }
  }
  return best;
}

std::string UnknownSubcommand(const std::string& name) {
  std::vector<std::string> names;
  std::string all;
  for (const RegisteredCommand& c : CommandRegistry()) {
    names.push_back(c.name);
    all += std::string(all.empty() ? "" : ", ") + c.name;
  }
  const std::string best = NearestName(Excerpt(name), names);
  return "unknown subcommand '" + Excerpt(name) + "' (" +
         (best.empty() ? "subcommands: " + all : "did you mean " + best + "?") + ")";
}

void RegisterSiteOptions(CLI::App* app, app::SiteSpec* site) {
  app->add_option("--lat", site->latitude_text,
                  "geodetic latitude of the site, deg, North positive; decimal (55.75), DMS "
                  "(55d45'00\"N, 55:45:00) or spaced (55 45 00 N). The data cannot check it: on "
                  "the seed's plan a wrong latitude (even the wrong hemisphere) is absorbed into "
                  "the g-drifts without a misfit, so check the site the output echoes");
  app->add_option("--height", site->height_m, "height of the site above the WGS84 ellipsoid, m")
      ->default_val(0.0);
  app->add_option("--site", site->site_file,
                  "site file (YAML: latitude_deg, height_m, optional g_mps2), instead of --lat");
}

}  // namespace dtg::cli
