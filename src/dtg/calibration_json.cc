#include "dtg/calibration_json.h"

#include <cmath>
#include <limits>

#include "dtg/atomic_file.h"
#include "dtg/error.h"
#include "dtg/file_kind.h"
#include "dtg/json_util.h"
#include "dtg/passport.h"
#include "dtg/units.h"

namespace dtg {

using ordered_json = nlohmann::ordered_json;

namespace {

// ---- writing ---------------------------------------------------------------------------------

ordered_json OrNull(const std::optional<double>& v) { return v ? ordered_json(*v) : nullptr; }

// The budget's lines in the file's (alphabetical) order.
ordered_json BudgetJson(const UncertaintyBudget& b) {
  ordered_json j = ordered_json::object();
  if (b.drift) j["drift"] = *b.drift;
  if (b.lock) j["lock"] = *b.lock;
  if (b.measurement) j["measurement"] = *b.measurement;
  if (b.noise) j["noise"] = *b.noise;
  if (b.stand) j["stand"] = *b.stand;
  return j;
}

ordered_json EstimateJson(const Estimate& e, const char* unit) {
  ordered_json j;
  j["value"] = e.value;
  j["sigma"] = OrNull(e.sigma);
  if (unit) j["unit"] = unit;
  if (!e.fitted) j["fitted"] = false;
  if (e.sigma && e.k95) {
    j["dof"] = e.dof ? ordered_json(*e.dof) : ordered_json("inf");
    j["U95"] = *e.k95 * *e.sigma;  // expanded uncertainty, coverage factor t_0.975(dof)
  }
  if (!e.budget.empty()) j["budget"] = BudgetJson(e.budget);
  return j;
}

ordered_json Vec2Json(const Eigen::Vector2d& v) { return {v(0), v(1)}; }

ordered_json RowJson(const RowResidual& r) {
  ordered_json j;
  j["gyro"] = r.gyro;
  j["start"] = r.start;
  j["position"] = r.position;
  if (r.line) j["line"] = r.line;
  j["residual_mA"] = Vec2Json(r.residual_mA);
  if (r.residual_sigma) j["residual_sigma"] = Vec2Json(*r.residual_sigma);
  if (r.leverage) j["leverage"] = Vec2Json(*r.leverage);
  if (r.chi2_drop) j["chi2_drop"] = *r.chi2_drop;
  if (r.deleted_residual_mA) j["deleted_residual_mA"] = Vec2Json(*r.deleted_residual_mA);
  if (r.weight) j["weight"] = *r.weight;
  return j;
}

ordered_json GyroJson(const GyroCalibration& g) {
  ordered_json gj;
  gj["id"] = g.id;
  ordered_json params;
  for (const ParameterEstimates::ConstEntry& p : g.parameters.Entries())
    params[p.info.name] = EstimateJson(p.estimate, p.info.unit);
  gj["parameters"] = params;
  ordered_json drift = ordered_json::object();
  for (const auto& [start, w0] : g.drift_deg_h)
    for (const ParameterInfo& info : kStartDriftTable)
      drift[start][info.name] = EstimateJson(w0[info.index], info.unit);
  gj["drift"] = drift;
  if (g.covariance.size() > 0) gj["covariance"] = GyroCovarianceJson(g);
  return gj;
}

}  // namespace

ordered_json ResultSiteJson(const ResultSite& s) {
  ordered_json j;
  j["latitude_deg"] = s.latitude_deg;
  j["height_m"] = s.height_m;
  j["g_mps2"] = s.g_mps2;
  j["g_source"] = s.g_source;
  j["earth_rate_horizontal_deg_h"] = s.earth_rate_horizontal_deg_h;
  j["earth_rate_vertical_deg_h"] = s.earth_rate_vertical_deg_h;
  return j;
}

ordered_json DriftWalkNoteJson(const DriftWalkNote& w) {
  ordered_json d;
  d["source"] = DriftWalkSourceName(w.source);
  d["value_deg_h_rth"] = w.value_deg_h_rth;
  if (const auto& e = w.estimate) {
    ordered_json est;
    est["value_deg_h_rth"] = e->value_deg_h_rth;
    est["u_deg_h_rth"] = OrNull(e->u_deg_h_rth);
    est["dof"] = e->dof;
    est["lower95_deg_h_rth"] = e->lower95_deg_h_rth;
    est["upper95_deg_h_rth"] = e->upper95_deg_h_rth;
    est["p_value"] = e->p_value;
    est["contrasts"] = e->contrasts;
    d["estimate"] = est;
  }
  if (!w.note.empty()) d["note"] = w.note;
  return d;
}

namespace {

ordered_json NoiseJson(const NoiseNotes& n) {
  ordered_json j = ordered_json::object();
  if (!n.estimated_sigmas.empty()) {
    j["estimated_sigmas"] = ordered_json::array();
    for (const PooledNoiseNote& g : n.estimated_sigmas)
      j["estimated_sigmas"].push_back({{"gyro", g.gyro},
                                       {"axis", g.axis ? "y" : "x"},
                                       {"rows", g.rows},
                                       {"dof", g.dof},
                                       {"bartlett_p", g.bartlett_p},
                                       {"pooled", g.pooled}});
  }
  if (n.drift_walk_deg_h_rth) j["drift_walk_deg_h_rth"] = *n.drift_walk_deg_h_rth;
  if (n.drift_walk) j["drift_walk"] = DriftWalkNoteJson(*n.drift_walk);
  if (!n.analysis.empty()) j["analysis"] = n.analysis;
  if (n.stand)
    j["stand"] = {{"passport", n.stand->passport},
                  {"covariance", n.stand->covariance},
                  {"angles", n.stand->angles}};
  if (n.budget) {
    if (!n.budget->not_computed.empty())
      j["budget"] = n.budget->not_computed;
    else
      j["budget"] = {
          {"method", n.budget->method}, {"rows", n.budget->rows}, {"closure", n.budget->closure}};
  }
  return j;
}

ordered_json FitJson(const CalibrationResult& r) {
  ordered_json f;
  f["residual_rms_deg_h"] = r.residual_rms_deg_h;
  f["dof"] = r.dof;
  f["chi2"] = OrNull(r.chi2);
  if (!r.consistency_test.empty()) {
    f["p_value"] = OrNull(r.p_value);
    f["consistent"] = r.consistent ? ordered_json(*r.consistent) : ordered_json(nullptr);
    f["test"] = r.consistency_test;
    if (!r.culprit.empty()) f["culprit"] = r.culprit;
  }
  const ordered_json details = FitDetailsJson(r);
  for (const auto& [k, v] : details.items()) f[k] = v;
  return f;
}

ordered_json ObservabilityJson(const CalibrationResult& r) {
  ordered_json o;
  o["rank"] = r.rank;
  o["parameters"] = r.parameter_count;
  o["unobservable"] = ordered_json::array();
  for (const UnobservableDirection& d : r.unobservable)
    o["unobservable"].push_back({{"parameters", d.parameters},
                                 {"weights", d.weights},
                                 {"relative_singular_value", d.relative_singular_value}});
  return o;
}

}  // namespace

// The labels, their units and the matrix (row-major); entry (i, j) is in unit_i x unit_j.
ordered_json GyroCovarianceJson(const GyroCalibration& g) {
  ordered_json c;
  c["labels"] = g.covariance_labels;
  c["units"] = ordered_json::array();
  for (const std::string& label : g.covariance_labels)
    c["units"].push_back(UnitOfParameter(label.substr(0, label.find('['))));
  c["entry_unit"] = "unit of the row's label x unit of the column's label";
  c["matrix"] = ordered_json::array();
  for (int i = 0; i < g.covariance.rows(); ++i) {
    ordered_json row = ordered_json::array();
    for (int k = 0; k < g.covariance.cols(); ++k) row.push_back(g.covariance(i, k));
    c["matrix"].push_back(row);
  }
  return c;
}

ordered_json PassportReferenceJson(const PassportReference& p) {
  ordered_json j =
      p.version ? ordered_json{{"archive", p.archive}, {"stand", p.stand}, {"version", *p.version}}
                : ordered_json{{"file", p.file}, {"stand", p.stand}};
  if (p.prior_conflict) j["prior_conflict"] = true;
  return j;
}

ordered_json PriorCheckJson(const PriorCheck& c) {
  ordered_json j{{"chi2", c.chi2},
                 {"dof", c.dof},
                 {"p_value", c.p_value},
                 {"conflict", c.conflict},
                 {"accepted", c.accepted}};
  ordered_json worst = ordered_json::array();
  for (const PriorCheck::Angle& a : c.worst)
    worst.push_back({{"angle", std::string(kAngleTable[a.component].name) + "[" + a.label + "]"},
                     {"prior_arcsec", a.prior_rad / kArcsecToRad},
                     {"prior_sigma_arcsec", a.prior_sigma_rad / kArcsecToRad},
                     {"estimate_arcsec", a.estimate_rad / kArcsecToRad},
                     {"z", a.z}});
  j["worst"] = worst;
  if (c.fitting_level_sigma_rad)
    j["fitting_level_prior_arcsec"] = *c.fitting_level_sigma_rad / kArcsecToRad;
  if (c.fitting_azimuth_sigma_rad)
    j["fitting_azimuth_prior_arcsec"] = *c.fitting_azimuth_sigma_rad / kArcsecToRad;
  return j;
}

ordered_json FitDetailsJson(const CalibrationResult& r) {
  ordered_json j = ordered_json::object();
  const FitDetails& d = r.details;
  if (d.opposite_pairs) j["opposite_pairs"] = *d.opposite_pairs;
  if (d.iterations) j["iterations"] = *d.iterations;
  if (d.spectral_radius) j["spectral_radius"] = *d.spectral_radius;
  if (!d.linear_solver.empty()) j["linear_solver"] = d.linear_solver;
  if (!d.termination.empty()) j["termination"] = d.termination;
  if (d.noise_level_mA) j["noise_level_mA"] = *d.noise_level_mA;
  if (!d.gauge.empty()) j["gauge"] = d.gauge;
  if (!d.inner_constraints.empty()) {
    nlohmann::ordered_json list = nlohmann::ordered_json::array();
    for (const InnerConstraint& c : d.inner_constraints) {
      nlohmann::ordered_json w = nlohmann::ordered_json::object();
      for (const auto& [label, a] : c.weights) w[label] = {a[0], a[1], a[2]};
      list.push_back({{"weights", w}, {"value_rad", c.value_rad}});
    }
    j["inner_constraints"] = list;
  }
  if (d.walk_covariance_starts) j["walk_covariance_starts"] = *d.walk_covariance_starts;
  if (!d.loss.empty()) j["loss"] = d.loss;
  const ResultProvenance& p = r.provenance;
  if (!p.session.empty()) j["session"] = p.session;
  if (p.passport) j["passport"] = PassportReferenceJson(*p.passport);
  if (!p.archive.empty()) j["archive"] = p.archive;
  if (!p.sessions.empty()) j["sessions"] = p.sessions;
  if (p.sim_seed) j["sim_seed"] = *p.sim_seed;
  return j;
}

ordered_json ToJson(const CalibrationResult& r) {
  ordered_json j;
  j["format"] = "dtg-calibration/1";
  j["method"] = MethodName(r.method);
  if (r.site) j["site"] = ResultSiteJson(*r.site);
  j["gyros"] = ordered_json::array();
  for (const GyroCalibration& g : r.gyros) j["gyros"].push_back(GyroJson(g));
  if (r.passport_deg) {
    ordered_json p = ordered_json::object();
    for (const auto& [label, a] : *r.passport_deg)
      for (const ParameterInfo& info : kAngleTable)
        p[label][std::string(info.name) + "_deg"] = EstimateJson(a[info.index], nullptr);
    j["passport"] = p;
    if (r.passport_covariance_rad2.size() > 0)
      j["passport_covariance"] = AngleCovarianceJson(r.passport_labels, r.passport_covariance_rad2);
  }
  if (r.prior_check) j["prior_check"] = PriorCheckJson(*r.prior_check);
  j["fit"] = FitJson(r);
  if (!r.noise.empty()) j["noise"] = NoiseJson(r.noise);
  if (!r.rows.empty()) {
    j["rows"] = ordered_json::array();
    for (const RowResidual& row : r.rows) j["rows"].push_back(RowJson(row));
  }
  j["observability"] = ObservabilityJson(r);
  return j;
}

void WriteCalibrationJson(const std::string& path, const CalibrationResult& r) {
  WriteFileAtomically(path, ToJson(r).dump(2) + "\n");
}

// ---- reading ---------------------------------------------------------------------------------

namespace {

// A JSON value with its path for messages: every check names the source and the path.
class Node {
 public:
  Node(const nlohmann::json& j, const std::string& source, std::string path)
      : j_(j), source_(source), path_(std::move(path)) {}

  const nlohmann::json& json() const { return j_; }
  bool Has(const char* key) const { return j_.is_object() && j_.contains(key); }
  bool HasValue(const char* key) const { return Has(key) && !j_[key].is_null(); }
  // A missing member is a null node (its checks name the path).
  Node operator[](const char* key) const { return Member(key); }
  Node Member(const std::string& key) const {
    static const nlohmann::json kNull;
    const bool has = j_.is_object() && j_.contains(key);
    return Node(has ? j_[key] : kNull, source_, path_ + "/" + key);
  }
  Node At(std::size_t i) const { return Node(j_[i], source_, path_ + "/" + std::to_string(i)); }

  [[noreturn]] void Fail(const std::string& expected) const {
    ThrowBadInput("calibration.format",
                  source_ + ": " + (path_.empty() ? "/" : path_) + ": expected " + expected);
  }
  const Node& Object() const {
    if (!j_.is_object()) Fail("an object");
    return *this;
  }
  const Node& Array() const {
    if (!j_.is_array()) Fail("an array");
    return *this;
  }
  std::size_t size() const { return j_.size(); }
  double Number() const {
    if (!j_.is_number() || !std::isfinite(j_.get<double>())) Fail("a finite number");
    return j_.get<double>();
  }
  int Integer() const {
    if (!j_.is_number_integer()) Fail("an integer");
    return j_.get<int>();
  }
  bool Bool() const {
    if (!j_.is_boolean()) Fail("true or false");
    return j_.get<bool>();
  }
  std::string String() const {
    if (!j_.is_string()) Fail("a string");
    return j_.get<std::string>();
  }
  // Optional members: absent or null keep the default.
  std::optional<double> OptNumber(const char* key) const {
    return HasValue(key) ? std::optional<double>((*this)[key].Number()) : std::nullopt;
  }
  std::optional<int> OptInteger(const char* key) const {
    return HasValue(key) ? std::optional<int>((*this)[key].Integer()) : std::nullopt;
  }
  std::string OptString(const char* key) const {
    return HasValue(key) ? (*this)[key].String() : std::string();
  }
  Eigen::Vector2d Vec2() const {
    Array();
    if (size() != 2) Fail("two numbers");
    return {At(0).Number(), At(1).Number()};
  }
  std::optional<Eigen::Vector2d> OptVec2(const char* key) const {
    return HasValue(key) ? std::optional<Eigen::Vector2d>((*this)[key].Vec2()) : std::nullopt;
  }
  std::vector<std::string> Strings() const {
    Array();
    std::vector<std::string> out;
    for (std::size_t i = 0; i < size(); ++i) out.push_back(At(i).String());
    return out;
  }
  Eigen::MatrixXd Matrix(int n) const {
    Array();
    if (static_cast<int>(size()) != n) Fail(std::to_string(n) + " rows");
    Eigen::MatrixXd m(n, n);
    for (int r = 0; r < n; ++r) {
      const Node row = At(r);
      row.Array();
      if (static_cast<int>(row.size()) != n) row.Fail(std::to_string(n) + " numbers");
      for (int c = 0; c < n; ++c) m(r, c) = row.At(c).Number();
    }
    return m;
  }

 private:
  const nlohmann::json& j_;
  const std::string& source_;
  std::string path_;
};

UncertaintyBudget ReadBudget(const Node& n) {
  n.Object();
  UncertaintyBudget b;
  b.drift = n.OptNumber("drift");
  b.lock = n.OptNumber("lock");
  b.measurement = n.OptNumber("measurement");
  b.noise = n.OptNumber("noise");
  b.stand = n.OptNumber("stand");
  return b;
}

Estimate ReadEstimate(const Node& n) {
  n.Object();
  Estimate e;
  e.value = n["value"].Number();
  e.sigma = n.OptNumber("sigma");
  if (n.Has("fitted")) e.fitted = n["fitted"].Bool();
  if (n.HasValue("dof")) {
    const Node dof = n["dof"];
    if (!(dof.json().is_string() && dof.json() == "inf")) e.dof = dof.Number();
  }
  if (const std::optional<double> U95 = n.OptNumber("U95"); U95 && e.sigma && *e.sigma > 0.0)
    e.k95 = *U95 / *e.sigma;
  if (n.Has("budget")) e.budget = ReadBudget(n["budget"]);
  return e;
}

std::array<Estimate, 2> ReadStartDrift(const Node& n) {
  n.Object();
  std::array<Estimate, 2> w0;
  for (const ParameterInfo& info : kStartDriftTable)
    if (n.Has(info.name)) w0[info.index] = ReadEstimate(n[info.name]);
  return w0;
}

void ReadCovariance(const Node& n, GyroCalibration* g) {
  n.Object();
  g->covariance_labels = n["labels"].Strings();
  g->covariance = n["matrix"].Matrix(static_cast<int>(g->covariance_labels.size()));
}

GyroCalibration ReadGyro(const Node& n) {
  n.Object();
  GyroCalibration g;
  if (n.Has("id")) g.id = n["id"].String();
  if (n.Has("parameters")) {
    const Node params = n["parameters"];
    params.Object();
    for (const auto& item : params.json().items()) {
      const ParameterInfo* info = FindGyroParameter(item.key());
      if (!info) params.Member(item.key()).Fail("a gyro parameter of the table");
      g.parameters[*info] = ReadEstimate(params.Member(item.key()));
    }
  }
  if (n.Has("drift")) {
    const Node drift = n["drift"];
    drift.Object();
    for (const auto& item : drift.json().items())
      g.drift_deg_h[item.key()] = ReadStartDrift(drift.Member(item.key()));
  }
  if (n.HasValue("covariance")) ReadCovariance(n["covariance"], &g);
  return g;
}

ResultSite ReadSite(const Node& n) {
  n.Object();
  ResultSite s;
  s.latitude_deg = n["latitude_deg"].Number();
  s.height_m = n.OptNumber("height_m").value_or(0.0);
  s.g_mps2 = n.OptNumber("g_mps2").value_or(0.0);
  s.g_source = n.OptString("g_source");
  s.earth_rate_horizontal_deg_h = n.OptNumber("earth_rate_horizontal_deg_h").value_or(0.0);
  s.earth_rate_vertical_deg_h = n.OptNumber("earth_rate_vertical_deg_h").value_or(0.0);
  return s;
}

PriorCheck ReadPriorCheck(const Node& c) {
  c.Object();
  PriorCheck out;
  out.chi2 = c["chi2"].Number();
  out.dof = c["dof"].Integer();
  out.p_value = c["p_value"].Number();
  out.conflict = c["conflict"].Bool();
  out.accepted = c.HasValue("accepted") && c["accepted"].Bool();
  if (c.HasValue("worst")) {
    const Node list = c["worst"];
    list.Array();
    for (std::size_t i = 0; i < list.size(); ++i) {
      const Node w = list.At(i);
      PriorCheck::Angle a;
      const std::string name = w["angle"].String();  // alpha[1A]
      const std::size_t open = name.find('['), close = name.rfind(']');
      const std::string component = name.substr(0, open);
      a.component = -1;
      for (const ParameterInfo& info : kAngleTable)
        if (component == info.name) a.component = info.index;
      if (open == std::string::npos || close != name.size() - 1 || a.component < 0)
        w["angle"].Fail("an angle such as alpha[1A]");
      a.label = name.substr(open + 1, close - open - 1);
      a.prior_rad = w["prior_arcsec"].Number() * kArcsecToRad;
      a.prior_sigma_rad = w["prior_sigma_arcsec"].Number() * kArcsecToRad;
      a.estimate_rad = w["estimate_arcsec"].Number() * kArcsecToRad;
      a.z = w["z"].Number();
      out.worst.push_back(a);
    }
  }
  if (c.HasValue("fitting_level_prior_arcsec"))
    out.fitting_level_sigma_rad = c["fitting_level_prior_arcsec"].Number() * kArcsecToRad;
  if (c.HasValue("fitting_azimuth_prior_arcsec"))
    out.fitting_azimuth_sigma_rad = c["fitting_azimuth_prior_arcsec"].Number() * kArcsecToRad;
  return out;
}

void ReadPassport(const Node& root, CalibrationResult* r) {
  if (root.HasValue("prior_check")) r->prior_check = ReadPriorCheck(root["prior_check"]);
  const Node p = root["passport"];
  p.Object();
  std::map<std::string, std::array<Estimate, 3>> angles;
  for (const auto& item : p.json().items()) {
    const Node pos = p.Member(item.key());
    pos.Object();
    for (const ParameterInfo& info : kAngleTable) {
      const std::string key = std::string(info.name) + "_deg";
      if (pos.Has(key.c_str())) angles[item.key()][info.index] = ReadEstimate(pos.Member(key));
    }
  }
  r->passport_deg = angles;
  if (!root.HasValue("passport_covariance")) return;
  const Node c = root["passport_covariance"];
  c.Object();
  const std::vector<std::string> names = c["parameters"].Strings();
  if (names.size() % 3 != 0) c["parameters"].Fail("three angles per position");
  for (std::size_t i = 0; i < names.size(); i += 3)
    r->passport_labels.push_back(names[i].substr(0, names[i].rfind('.')));
  r->passport_covariance_rad2 =
      c["matrix"].Matrix(static_cast<int>(names.size())) * (kDegToRad * kDegToRad);
}

void ReadFit(const Node& f, CalibrationResult* r) {
  f.Object();
  r->residual_rms_deg_h = f.OptNumber("residual_rms_deg_h").value_or(0.0);
  r->dof = f.OptInteger("dof").value_or(0);
  r->chi2 = f.OptNumber("chi2");
  r->p_value = f.OptNumber("p_value");
  if (f.HasValue("consistent")) r->consistent = f["consistent"].Bool();
  r->consistency_test = f.OptString("test");
  r->culprit = f.OptString("culprit");
  FitDetails& d = r->details;
  d.opposite_pairs = f.OptInteger("opposite_pairs");
  d.iterations = f.OptInteger("iterations");
  d.spectral_radius = f.OptNumber("spectral_radius");
  d.linear_solver = f.OptString("linear_solver");
  d.termination = f.OptString("termination");
  d.noise_level_mA = f.OptNumber("noise_level_mA");
  d.gauge = f.OptString("gauge");
  if (f.HasValue("inner_constraints")) {
    const Node list = f["inner_constraints"];
    list.Array();
    for (std::size_t i = 0; i < list.size(); ++i) {
      const Node c = list.At(i);
      InnerConstraint ic;
      ic.value_rad = c["value_rad"].Number();
      const Node w = c["weights"];
      w.Object();
      for (const auto& item : w.json().items()) {
        const Node a = w.Member(item.key());
        const std::string& label = item.key();
        a.Array();
        if (a.size() != 3) a.Fail("three numbers (alpha, beta, gamma)");
        ic.weights[label] = {a.At(0).Number(), a.At(1).Number(), a.At(2).Number()};
      }
      d.inner_constraints.push_back(ic);
    }
  }
  d.walk_covariance_starts = f.OptInteger("walk_covariance_starts");
  d.loss = f.OptString("loss");
  ResultProvenance& p = r->provenance;
  p.session = f.OptString("session");
  p.archive = f.OptString("archive");
  if (f.HasValue("sessions")) p.sessions = f["sessions"].Strings();
  if (f.HasValue("sim_seed")) {
    const nlohmann::json& seed = f["sim_seed"].json();
    if (!seed.is_number_unsigned()) f["sim_seed"].Fail("a whole number >= 0");
    p.sim_seed = seed.get<std::uint64_t>();
  }
  if (f.HasValue("passport")) {
    const Node n = f["passport"];
    n.Object();
    PassportReference ref;
    ref.file = n.OptString("file");
    ref.archive = n.OptString("archive");
    ref.stand = n.OptString("stand");
    ref.version = n.OptInteger("version");
    if (n.HasValue("prior_conflict")) ref.prior_conflict = n["prior_conflict"].Bool();
    p.passport = ref;
  }
}

NoiseNotes ReadNoise(const Node& n) {
  n.Object();
  NoiseNotes out;
  if (n.Has("estimated_sigmas")) {
    const Node list = n["estimated_sigmas"];
    list.Array();
    for (std::size_t i = 0; i < list.size(); ++i) {
      const Node e = list.At(i);
      e.Object();
      PooledNoiseNote g;
      g.gyro = e.OptString("gyro");
      g.axis = e.OptString("axis") == "y" ? 1 : 0;
      g.rows = e.OptInteger("rows").value_or(0);
      g.dof = e.OptNumber("dof").value_or(0.0);
      g.bartlett_p = e.OptNumber("bartlett_p").value_or(1.0);
      if (e.Has("pooled")) g.pooled = e["pooled"].Bool();
      out.estimated_sigmas.push_back(g);
    }
  }
  out.drift_walk_deg_h_rth = n.OptNumber("drift_walk_deg_h_rth");
  // Absent in results written before the walk's source was recorded.
  if (n.HasValue("drift_walk")) {
    const Node d = n["drift_walk"];
    d.Object();
    DriftWalkNote w;
    const std::optional<DriftWalkSource> source = DriftWalkSourceFromName(d["source"].String());
    if (!source) d["source"].Fail("\"given\", \"gyro description\", \"estimated\" or \"none\"");
    w.source = *source;
    w.value_deg_h_rth = d["value_deg_h_rth"].Number();
    if (d.HasValue("estimate")) {
      const Node e = d["estimate"];
      e.Object();
      DriftWalkEstimateNote est;
      est.value_deg_h_rth = e["value_deg_h_rth"].Number();
      est.u_deg_h_rth = e.OptNumber("u_deg_h_rth");
      est.dof = e.OptNumber("dof").value_or(0.0);
      est.lower95_deg_h_rth = e.OptNumber("lower95_deg_h_rth").value_or(0.0);
      est.upper95_deg_h_rth = e["upper95_deg_h_rth"].Number();
      est.p_value = e.OptNumber("p_value").value_or(1.0);
      est.contrasts = e.OptInteger("contrasts").value_or(0);
      w.estimate = est;
    }
    w.note = d.OptString("note");
    out.drift_walk = w;
  }
  out.analysis = n.OptString("analysis");
  if (n.HasValue("stand")) {
    const Node s = n["stand"];
    s.Object();
    out.stand = StandUncertaintyNote{s.OptString("passport"), s.OptString("covariance"),
                                     s.OptInteger("angles").value_or(0)};
  }
  if (n.HasValue("budget")) {
    const Node b = n["budget"];
    BudgetNote note;
    if (b.json().is_string()) {
      note.not_computed = b.String();
    } else {
      b.Object();
      note.method = b.OptString("method");
      note.rows = b.OptInteger("rows").value_or(0);
      note.closure = b.OptNumber("closure").value_or(0.0);
    }
    out.budget = note;
  }
  return out;
}

RowResidual ReadRow(const Node& n) {
  n.Object();
  RowResidual r;
  r.gyro = n.OptString("gyro");
  r.start = n.OptString("start");
  r.position = n.OptString("position");
  r.line = n.OptInteger("line").value_or(0);
  if (n.Has("residual_mA")) r.residual_mA = n["residual_mA"].Vec2();
  r.residual_sigma = n.OptVec2("residual_sigma");
  r.leverage = n.OptVec2("leverage");
  r.chi2_drop = n.OptNumber("chi2_drop");
  r.deleted_residual_mA = n.OptVec2("deleted_residual_mA");
  r.weight = n.OptNumber("weight");
  return r;
}

void ReadObservability(const Node& o, CalibrationResult* r) {
  o.Object();
  r->rank = o.OptInteger("rank").value_or(0);
  r->parameter_count = o.OptInteger("parameters").value_or(0);
  if (!o.Has("unobservable")) return;
  const Node list = o["unobservable"];
  list.Array();
  for (std::size_t i = 0; i < list.size(); ++i) {
    const Node d = list.At(i);
    d.Object();
    UnobservableDirection u;
    u.parameters = d["parameters"].Strings();
    const Node w = d["weights"];
    w.Array();
    for (std::size_t k = 0; k < w.size(); ++k) u.weights.push_back(w.At(k).Number());
    u.relative_singular_value = d.OptNumber("relative_singular_value").value_or(0.0);
    r->unobservable.push_back(u);
  }
}

}  // namespace

CalibrationResult CalibrationFromJson(const nlohmann::json& j, const std::string& source) {
  const Node root(j, source, "");
  root.Object();
  RefuseOtherKind("calibration.format", source, JsonFileKind(j), {"dtg-calibration/1"});
  if (!root.Has("format") || root["format"].json() != "dtg-calibration/1")
    root["format"].Fail("\"dtg-calibration/1\" (the result solve and certify write)");
  CalibrationResult r;
  const std::string method = root["method"].String();
  const std::optional<Method> m = MethodFromName(method);
  if (!m) root["method"].Fail("analytic, iterative or joint");
  r.method = *m;
  if (root.HasValue("site")) r.site = ReadSite(root["site"]);
  const Node gyros = root["gyros"];
  gyros.Array();
  if (gyros.size() == 0) gyros.Fail("at least one gyro");
  for (std::size_t i = 0; i < gyros.size(); ++i) r.gyros.push_back(ReadGyro(gyros.At(i)));
  if (root.HasValue("passport")) ReadPassport(root, &r);
  if (root.Has("fit")) ReadFit(root["fit"], &r);
  if (root.Has("noise")) r.noise = ReadNoise(root["noise"]);
  if (root.Has("rows")) {
    const Node rows = root["rows"];
    rows.Array();
    for (std::size_t i = 0; i < rows.size(); ++i) r.rows.push_back(ReadRow(rows.At(i)));
  }
  if (root.Has("observability")) ReadObservability(root["observability"], &r);
  return r;
}

CalibrationResult CalibrationFromJsonText(const std::string& text, const std::string& source) {
  return CalibrationFromJson(ParseJsonText(text, source, "calibration"), source);
}

}  // namespace dtg
