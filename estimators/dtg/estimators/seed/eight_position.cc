#include "dtg/estimators/seed/eight_position.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <numeric>
#include <set>
#include <tuple>
#include <unordered_map>

#include "dtg/dtg_model.h"
#include "dtg/error.h"
#include "dtg/units.h"

namespace dtg {

namespace {

// Angles are compared as written in the file, within this much (a hand-typed 90 vs 90.0000001).
constexpr double kAngleMatch_deg = 1e-6;

double Wrap360(double a_deg) {
  double w = std::fmod(a_deg, 360.0);
  if (w < 0) w += 360.0;
  return w;
}

bool SameAngle(double a_deg, double b_deg) {
  const double d = std::fabs(Wrap360(a_deg - b_deg));
  return d < kAngleMatch_deg || std::fabs(d - 360.0) < kAngleMatch_deg;
}

// For each position k of `rows`, the position of the first row with the same (start, position,
// base azimuth modulo 360).
std::vector<int> FirstOfKey(const MeasurementSet& set, const std::vector<int>& rows) {
  auto key = [&](int k) {
    const MeasurementRow& r = set.rows[rows[k]];
    return std::tuple<const std::string&, const std::string&, double>(r.start, r.position,
                                                                      Wrap360(r.base_azimuth_deg));
  };
  std::vector<int> order(rows.size());
  std::iota(order.begin(), order.end(), 0);
  // Stable: within a key the positions keep their order, so the first is the key's first row.
  std::stable_sort(order.begin(), order.end(), [&](int a, int b) { return key(a) < key(b); });
  std::vector<int> first(rows.size());
  for (std::size_t i = 0; i < order.size(); ++i)
    first[order[i]] =
        i > 0 && !(key(order[i - 1]) < key(order[i])) ? first[order[i - 1]] : order[i];
  return first;
}

// A message lists this many items at most (a file of 10^6 rows must not make a 10^6-line error).
constexpr std::size_t kListed = 10;

// The two theta groups: the one whose spin axis is nearest the vertical first. Throws
// seed.structure (unanswerable) when there are not exactly two.
std::array<double, 2> ThetaGroups(const EightPositionProblem& p, const std::string& gyro) {
  std::vector<double> thetas;
  for (const PositionObservation& o : p.observations) {
    bool known = false;
    for (double t : thetas) known = known || SameAngle(t, o.theta_deg);
    if (!known) thetas.push_back(o.theta_deg);
    if (thetas.size() > kListed) break;  // enough to refuse, and to name
  }
  if (thetas.size() != 2) {
    std::string list;
    for (std::size_t k = 0; k < thetas.size() && k < kListed; ++k)
      list += fmt::format("{}{:g}", list.empty() ? "" : ", ", thetas[k]);
    if (thetas.size() > kListed) list += ", ...";
    ThrowUnanswerable("seed.structure",
                      fmt::format("gyro '{}': the analytic and iterative methods need exactly two "
                                  "theta groups (e.g. 0 and 90 deg); the file has theta = {} deg. "
                                  "Use {} for other plans.",
                                  gyro, list, RequestField("method", "joint")),
                      Reason::kUnspecified, {}, {{"method", "joint"}});
  }
  if (std::fabs(std::cos(thetas[1] * kDegToRad)) > std::fabs(std::cos(thetas[0] * kDegToRad)))
    std::swap(thetas[0], thetas[1]);
  return {thetas[0], thetas[1]};
}

// Opposite pairs within one start and one base azimuth: for each observation in turn, the first
// later one of its start that is its opposite. Searched among the start's observations only, so
// that a file of many starts costs time linear in its rows. Throws seed.structure when a group
// has fewer than two pairs, naming the first unpaired observations.
void FindOppositePairs(const std::string& gyro, EightPositionProblem* problem) {
  EightPositionProblem& p = *problem;
  std::vector<std::vector<int>> of_start(p.starts.size());  // ascending
  for (std::size_t i = 0; i < p.observations.size(); ++i)
    of_start[p.observations[i].start_index].push_back(static_cast<int>(i));
  std::vector<std::string> unpaired;
  std::size_t unpaired_count = 0;
  for (int g = 0; g < 2; ++g) {
    std::vector<bool> used(p.observations.size(), false);
    for (size_t i = 0; i < p.observations.size(); ++i) {
      const PositionObservation& a = p.observations[i];
      if (used[i] || !SameAngle(a.theta_deg, p.group_theta_deg[g])) continue;
      const std::vector<int>& same_start = of_start[a.start_index];
      for (auto it = std::upper_bound(same_start.begin(), same_start.end(), static_cast<int>(i));
           it != same_start.end(); ++it) {
        const std::size_t k = static_cast<std::size_t>(*it);
        const PositionObservation& c = p.observations[k];
        if (used[k] || !SameAngle(c.theta_deg, a.theta_deg) ||
            !SameAngle(c.base_azimuth_deg, a.base_azimuth_deg) ||
            !SameAngle(c.phi_deg, a.phi_deg + 180.0))
          continue;
        used[i] = used[k] = true;
        p.pairs[g].push_back({static_cast<int>(i), static_cast<int>(k)});
        break;
      }
      if (used[i]) continue;
      if (unpaired.size() < kListed)
        unpaired.push_back(fmt::format("{} (start {}, phi {:g} deg: no phi {:g} deg in that start)",
                                       a.label, a.start_id, a.phi_deg, Wrap360(a.phi_deg + 180.0)));
      ++unpaired_count;
    }
  }
  for (int g = 0; g < 2; ++g) {
    if (p.pairs[g].size() < 2) {
      std::string have;
      for (const OppositePair& pr : p.pairs[g])
        have += fmt::format(" {}/{}", p.observations[pr.a].label, p.observations[pr.c].label);
      std::string missing;
      for (const std::string& u : unpaired) missing += "\n  unpaired: " + u;
      if (unpaired_count > unpaired.size())
        missing += fmt::format("\n  ... and {} more unpaired", unpaired_count - unpaired.size());
      ThrowUnanswerable(
          "seed.structure",
          fmt::format("gyro '{}': theta = {:g} deg group has {} opposite-position pair(s) in one "
                      "start (found:{}); the seed's method needs two (phi and phi+180, e.g. "
                      "A/C and B/D){}",
                      gyro, p.group_theta_deg[g], p.pairs[g].size(), have.empty() ? " none" : have,
                      missing));
    }
  }
}

}  // namespace

std::vector<std::string> GyroIds(const MeasurementSet& set) {
  std::vector<std::string> ids;
  std::set<std::string> seen;
  for (const MeasurementRow& r : set.rows)
    if (seen.insert(r.gyro).second) ids.push_back(r.gyro);
  return ids;
}

std::vector<GyroRows> RowsByGyro(const MeasurementSet& set) {
  std::vector<GyroRows> out;
  std::unordered_map<std::string, std::size_t> index;
  for (std::size_t i = 0; i < set.rows.size(); ++i) {
    const auto [it, fresh] = index.try_emplace(set.rows[i].gyro, out.size());
    if (fresh) out.push_back({set.rows[i].gyro, {}});
    out[it->second].rows.push_back(static_cast<int>(i));
  }
  return out;
}

EightPositionProblem BuildEightPositionProblem(const MeasurementSet& set, const std::string& gyro,
                                               const StandPassport& passport, const Site& site) {
  GyroRows rows{gyro, {}};
  for (std::size_t i = 0; i < set.rows.size(); ++i)
    if (set.rows[i].gyro == gyro) rows.rows.push_back(static_cast<int>(i));
  return BuildEightPositionProblem(set, rows, passport, site);
}

EightPositionProblem BuildEightPositionProblem(const MeasurementSet& set, const GyroRows& gyro,
                                               const StandPassport& passport, const Site& site) {
  EightPositionProblem p;
  p.gyro = gyro.gyro;
  const Eigen::Vector3d w_g_deg_h = site.EarthRate_g_deg_h();

  // Average repeated rows of one (start, position, base azimuth): the rows' first of each key,
  // found by sorting row positions by key (no copy of the names per row, as a map of keys would
  // hold).
  const std::vector<int> first = FirstOfKey(set, gyro.rows);
  std::vector<int> observation_of(gyro.rows.size(), -1);  // by position in gyro.rows
  std::unordered_map<Label, int> start_index;
  p.has_sigmas = set.rows.front().sigma_J_mA.has_value();
  p.observations.reserve(gyro.rows.size());
  for (std::size_t k = 0; k < gyro.rows.size(); ++k) {
    const int row_index = gyro.rows[k];
    const MeasurementRow& r = set.rows[row_index];
    int& slot = observation_of[first[k]];
    if (slot < 0) {
      slot = static_cast<int>(p.observations.size());
      PositionObservation o;
      o.start_id = r.start;
      o.label = r.position;
      o.theta_deg = r.theta_deg;
      o.phi_deg = r.phi_deg;
      o.base_azimuth_deg = r.base_azimuth_deg;
      auto [s, fresh] = start_index.emplace(r.start, static_cast<int>(p.starts.size()));
      if (fresh) p.starts.push_back(r.start);
      o.start_index = s->second;
      // With sigmas, the sum of the rows' variances until the mean is taken below.
      if (p.has_sigmas) o.sigma_J_mA = Eigen::Vector2d::Zero();
      p.observations.push_back(o);
    }
    PositionObservation& o = p.observations[slot];
    o.J_mA += r.J_mA;
    o.dwell_s += r.duration_s.value_or(0.0);
    if (r.sigma_J_mA && o.sigma_J_mA) *o.sigma_J_mA += r.sigma_J_mA->cwiseAbs2();
    ++o.rows;
  }
  p.observations.shrink_to_fit();
  // Each observation's rows, in the order of gyro.rows (ascending).
  p.set_rows_begin.assign(p.observations.size() + 1, 0);
  for (std::size_t i = 0; i < p.observations.size(); ++i)
    p.set_rows_begin[i + 1] = p.set_rows_begin[i] + p.observations[i].rows;
  p.set_rows.resize(gyro.rows.size());
  {
    std::vector<int> at(p.set_rows_begin.begin(), p.set_rows_begin.end() - 1);
    for (std::size_t k = 0; k < gyro.rows.size(); ++k)
      p.set_rows[at[observation_of[first[k]]]++] = gyro.rows[k];
  }
  if (p.observations.empty())
    ThrowBadInput("seed.gyro", set.source + ": no rows for gyro '" + gyro.gyro + "'");
  for (size_t i = 0; i < p.observations.size(); ++i) {
    PositionObservation& o = p.observations[i];
    o.J_mA /= o.rows;
    // The mean of k rows with variances s_i^2 has variance sum(s_i^2) / k^2.
    if (p.has_sigmas) o.sigma_J_mA = Eigen::Vector2d(o.sigma_J_mA->cwiseSqrt() / o.rows);
    const std::array<double, 3> e = passport.AnglesRad(o.label);
    const Mat3<double> At = CaseFromGeo(o.theta_deg * kDegToRad, o.phi_deg * kDegToRad,
                                        o.base_azimuth_deg * kDegToRad, e[0], e[1], e[2]);
    const CaseInputs<double> in = CaseInputsOf(At, w_g_deg_h);
    o.w_deg_h = in.w_c_deg_h.head<2>();
    o.n_g = in.n_c_g;
  }

  p.group_theta_deg = ThetaGroups(p, gyro.gyro);
  FindOppositePairs(gyro.gyro, &p);
  return p;
}

}  // namespace dtg
