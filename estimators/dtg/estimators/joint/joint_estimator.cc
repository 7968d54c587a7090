// JointCalibration: builds one ceres::Problem over every row, solves it, and turns the Jacobian
// at the solution into sigmas and an observability report. The autodiff cost functor is
// instantiated here only (compile time: one heavy translation unit).
#include "dtg/estimators/joint/joint_estimator.h"

#include <ceres/loss_function.h>
#include <ceres/ordered_groups.h>
#include <ceres/problem.h>
#include <ceres/solver.h>
#include <fmt/format.h>

#include <Eigen/Cholesky>
#include <Eigen/QR>
#include <algorithm>
#include <cmath>
#include <map>
#include <memory>
#include <set>
#include <stdexcept>
#include <unordered_map>

#include "dtg/error.h"
#include "dtg/estimators/consistency/drift_walk.h"
#include "dtg/estimators/consistency/geometry_diagnosis.h"
#include "dtg/estimators/joint/column_layout.h"
#include "dtg/estimators/joint/current_residual.h"
#include "dtg/estimators/joint/gyro_block_residual.h"
#include "dtg/estimators/joint/problem_jacobian.h"
#include "dtg/estimators/joint/rate_space_fit.h"
#include "dtg/estimators/joint/start_gls_residual.h"
#include "dtg/estimators/observability/observability.h"
#include "dtg/units.h"

namespace dtg {

void JointOptions::Validate() const {
  CheckInRange("request.loss_scale", "loss_scale", loss_scale, kLossScaleRange, "sigma");
  CheckInRange("request.null_threshold", "null_threshold", null_threshold, kThresholdRange, "");
  CheckInRange("request.near_threshold", "near_threshold", near_threshold,
               {null_threshold, 1.0, false, true}, "");
  CheckInRange("request.gauge_sigma_rad", "gauge_sigma_rad", gauge_sigma_rad, kGaugeSigmaRange_rad,
               "rad");
  CheckInRange("request.joint_max_iterations", "joint_max_iterations", max_iterations, kCountRange,
               "");
  CheckInRange("request.threads", "threads", num_threads, kThreadCountRange, "");
  CheckInRange("request.noise_level_passes", "noise_level_passes", noise_level_passes, kCountRange,
               "");
  CheckInRange("request.drift_walk_deg_h_rth", "drift_walk_deg_h_rth", drift_walk_deg_h_rth,
               kDriftWalkRange_deg_h_rth, "deg/h/rt(h)");
}

namespace {

struct GyroState {
  std::string id;
  std::array<double, kScaleSize> scale{};
  std::array<double, kGDriftSize> gdrift{};
  std::array<double, 1> wh{};
  std::vector<Label> starts;
  std::unordered_map<Label, int> start_index;
  std::vector<std::array<double, kStartDriftSize>> w0;
  std::vector<int> rows;
};

struct PositionState {
  std::string label;
  std::array<double, kAngleSize> angles_rad{};
  std::array<std::optional<double>, kAngleSize> prior_sigma_rad{};
  std::array<double, kAngleSize> prior_rad{};
};

// A row's place in the fit. Its nominal rotation A(theta, phi) R3(psi) is made again from the
// row where it is needed (SetPositionOf) rather than kept: 72 bytes a row.
struct RowIndex {
  int gyro = 0, start = 0, position = 0;
};

// A(theta, phi) R3(psi) of a row: the nominal geographic-to-case rotation.
Eigen::Matrix3d SetPositionOf(const MeasurementRow& row) {
  return SetPosition(row.theta_deg * kDegToRad, row.phi_deg * kDegToRad) *
         R3(row.base_azimuth_deg * kDegToRad);
}

// The fit's state: gyros, starts and positions in the order the rows first name them (the
// order of the columns and of the result).
struct Layout {
  std::vector<GyroState> gyros;
  std::vector<PositionState> positions;
  std::vector<RowIndex> rows;
  bool has_sigmas = false;
  // With the passport estimated: the inner constraints (AngleGaugeResidual), weights per
  // position in the order of `positions`.
  struct Gauge {
    std::vector<std::array<double, kAngleSize>> weights;
    double value_rad = 0.0;
  };
  std::vector<Gauge> gauges;
};

Layout MakeLayout(const MeasurementSet& set, const StandPassport& passport) {
  Layout L;
  std::unordered_map<std::string, int> gyro_index, position_index;
  L.has_sigmas = !set.rows.empty() && set.rows.front().sigma_J_mA.has_value();
  L.rows.reserve(set.rows.size());
  for (const MeasurementRow& row : set.rows) {
    auto [git, gnew] = gyro_index.try_emplace(row.gyro, static_cast<int>(L.gyros.size()));
    if (gnew) {
      L.gyros.emplace_back();
      L.gyros.back().id = row.gyro;
    }
    GyroState& g = L.gyros[git->second];
    auto [sit, snew] = g.start_index.try_emplace(row.start, static_cast<int>(g.starts.size()));
    if (snew) {
      g.starts.push_back(row.start);
      g.w0.push_back({0.0, 0.0});
    }
    auto [pit, pnew] =
        position_index.try_emplace(row.position, static_cast<int>(L.positions.size()));
    if (pnew) {
      PositionState p;
      p.label = row.position;
      p.angles_rad = passport.AnglesRad(row.position);
      p.prior_rad = p.angles_rad;
      const auto e = passport.positions.find(row.position);
      if (e != passport.positions.end()) p.prior_sigma_rad = e->second.sigma_rad;
      L.positions.push_back(p);
    }
    RowIndex ri;
    ri.gyro = git->second;
    ri.start = sit->second;
    ri.position = pit->second;
    g.rows.push_back(static_cast<int>(L.rows.size()));
    L.rows.push_back(ri);
  }
  return L;
}

ColumnLayout ColumnsOf(const Layout& L, const JointOptions& o) {
  std::vector<GyroStarts> gyros;
  for (const GyroState& g : L.gyros) gyros.push_back({g.id, g.starts});
  std::vector<std::string> labels;
  for (const PositionState& p : L.positions) labels.push_back(p.label);
  return MakeColumnLayout(gyros, labels, o.fit_wh, o.estimate_passport);
}

// Starting values: seed eq. 2 is linear in (K, Wn, wh, w0) once the angles are fixed, so the
// rate-space linear solution (dtg/rate_space_fit.h, angles at their starting values) gives them;
// on noise-free data with the true passport it is already the answer.
void InitialiseGyro(const RateSpaceFit& fit, bool fit_wh, GyroState* g) {
  g->scale = fit.parameters.scale_deg_h_mA;
  g->gdrift = fit.parameters.gdrift_deg_h_g;
  g->wh[0] = fit_wh ? fit.parameters.wh_deg_h_g2 : 0.0;
  for (size_t s = 0; s < g->starts.size(); ++s) g->w0[s] = {fit.w0_deg_h[s](0), fit.w0_deg_h[s](1)};
  if (!fit.ScaleInvertible())
    ThrowUnanswerable("joint.singular-scale",
                      fmt::format("gyro {}: the rows do not determine the scale matrix K (its "
                                  "starting value is singular); the plan needs positions that "
                                  "turn the Earth rate in the case's x-y plane",
                                  g->id),
                      Reason::kSingular);
}

// The layout of the rows with every gyro at its starting values.
Layout StartingLayout(const MeasurementSet& set, const StandPassport& passport, const Site& site,
                      const JointOptions& o) {
  Layout L = MakeLayout(set, passport);
  const std::vector<RateSpaceFit> start = FitRateSpace(set, passport, site, o.fit_wh);
  for (size_t i = 0; i < L.gyros.size(); ++i) InitialiseGyro(start[i], o.fit_wh, &L.gyros[i]);
  return L;
}

// Every parameter block of one Ceres problem in one array: the columns in their ColumnLayout
// order, then the held blocks (each gyro's wh when it is not fitted, the angles when the passport
// is held). Why one array: Ceres orders the blocks of an elimination group by address (its
// ParameterBlockOrdering is a std::set<double*>), and that order is the order in which the Schur
// eliminator sums the gyros' contributions to the reduced system. Blocks in separate allocations
// were summed in whatever order malloc had placed them, so two identical calls in one process
// (a Python session, a study) differed in their last digits; here the order is the columns'.
// With one block per gyro the gyro's columns are its block (GyroColumns::BlockLayout).
class ParameterStore {
 public:
  ParameterStore(const ColumnLayout& columns, const Layout& L) : columns_(&columns) {
    int held = columns.size();
    for (const GyroColumns& g : columns.gyros) held_wh_.push_back(g.wh >= 0 ? -1 : held++);
    for (size_t p = 0; p < L.positions.size(); ++p) {
      held_angles_.push_back(columns.angles.empty() ? held : -1);
      if (columns.angles.empty()) held += kAngleSize;
    }
    values_.assign(held, 0.0);
    Pack(L);
  }
  double* Scale(int g) { return &values_[columns_->gyros[g].scale]; }
  double* GDrift(int g) { return &values_[columns_->gyros[g].gdrift]; }
  double* Wh(int g) {
    const int wh = columns_->gyros[g].wh;
    return &values_[wh >= 0 ? wh : held_wh_[g]];
  }
  double* W0(int g, int s) { return &values_[columns_->gyros[g].w0[s]]; }
  double* GyroBlock(int g) { return &values_[columns_->gyros[g].begin]; }
  double* Angles(int p) {
    return &values_[columns_->angles.empty() ? held_angles_[p] : columns_->angles[p]];
  }
  // The solution back into the fit's state.
  void Unpack(Layout* L) {
    for (size_t g = 0; g < L->gyros.size(); ++g) {
      GyroState& G = L->gyros[g];
      const int gi = static_cast<int>(g);
      std::copy_n(Scale(gi), kScaleSize, G.scale.begin());
      std::copy_n(GDrift(gi), kGDriftSize, G.gdrift.begin());
      G.wh[0] = *Wh(gi);
      for (size_t s = 0; s < G.starts.size(); ++s)
        std::copy_n(W0(gi, static_cast<int>(s)), kStartDriftSize, G.w0[s].begin());
    }
    for (size_t p = 0; p < L->positions.size(); ++p)
      std::copy_n(Angles(static_cast<int>(p)), kAngleSize, L->positions[p].angles_rad.begin());
  }

 private:
  void Pack(const Layout& L) {
    for (size_t g = 0; g < L.gyros.size(); ++g) {
      const GyroState& G = L.gyros[g];
      const int gi = static_cast<int>(g);
      std::copy(G.scale.begin(), G.scale.end(), Scale(gi));
      std::copy(G.gdrift.begin(), G.gdrift.end(), GDrift(gi));
      *Wh(gi) = G.wh[0];
      for (size_t s = 0; s < G.starts.size(); ++s)
        std::copy(G.w0[s].begin(), G.w0[s].end(), W0(gi, static_cast<int>(s)));
    }
    for (size_t p = 0; p < L.positions.size(); ++p)
      std::copy(L.positions[p].angles_rad.begin(), L.positions[p].angles_rad.end(),
                Angles(static_cast<int>(p)));
  }
  const ColumnLayout* columns_;
  std::vector<double> values_;
  std::vector<int> held_wh_, held_angles_;  // offsets of the held blocks; -1: fitted
};

struct BuiltProblem {
  BuiltProblem(const ColumnLayout& c, const Layout& L) : columns(&c), store(c, L) {
    ceres::Problem::Options po;
    po.enable_fast_removal = false;
    problem = std::make_unique<ceres::Problem>(po);
  }
  const ColumnLayout* columns;
  ParameterStore store;
  std::unique_ptr<ceres::Problem> problem;
  std::vector<double*> variable_blocks;  // in column order of the analysis
  int next_column = 0;                   // the column the next variable block must start at
  int priors = 0, gauge = 0, data_residuals = 0;
  int gls_starts = 0;                                  // starts fitted with their walk covariance
  std::vector<ceres::ResidualBlockId> residual_order;  // the gauge, when present, last
  // Schur ordering: the blocks eliminated first (each start's w0, or each gyro's whole block
  // when per_gyro) and the rest (the gyro parameters unless per_gyro, the passport angles).
  std::vector<double*> eliminated_blocks;
  std::vector<double*> reduced_blocks;
  bool per_gyro = false;
  // Adds a variable block whose columns start at `first_column`: the Jacobian's columns follow
  // variable_blocks, so each block must begin where the previous one ended (a std::logic_error
  // otherwise, a bug in the caller: the columns would be read back under the wrong names).
  void AddVariableBlock(double* block, int first_column, bool eliminated) {
    const int size = problem->ParameterBlockSize(block);
    if (first_column != next_column || first_column + size > columns->size())
      throw std::logic_error("joint fit: a parameter block out of its column order");
    variable_blocks.push_back(block);
    (eliminated ? eliminated_blocks : reduced_blocks).push_back(block);
    next_column += size;
  }
  // A measurement term of gyro gi's start s over `angles`; `inner` takes (scale, gdrift, wh, w0,
  // angles...). Per start: one residual block. Per gyro: the terms of a gyro over one angle block
  // wait in `pending` to become one residual block (AddPendingTerms), unless the term has a loss
  // (which acts on a residual block's whole norm) or several angle blocks (a start's GLS term),
  // then it is a block of its own.
  void AddMeasurement(int gi, int s, ceres::CostFunction* inner, ceres::LossFunction* loss,
                      const std::vector<double*>& angles) {
    if (!per_gyro) {
      std::vector<double*> blocks = {store.Scale(gi), store.GDrift(gi), store.Wh(gi),
                                     store.W0(gi, s)};
      blocks.insert(blocks.end(), angles.begin(), angles.end());
      residual_order.push_back(problem->AddResidualBlock(inner, loss, blocks));
      return;
    }
    GyroTerm t;
    t.inner.reset(inner);
    t.start = s;
    if (loss || angles.size() != 1) {
      std::vector<GyroTerm> one;
      one.push_back(std::move(t));
      std::vector<double*> blocks = {store.GyroBlock(gi)};
      blocks.insert(blocks.end(), angles.begin(), angles.end());
      residual_order.push_back(problem->AddResidualBlock(
          new GyroBlockResidual(std::move(one), BlockLayout(gi), static_cast<int>(angles.size())),
          loss, blocks));
      return;
    }
    pending[{gi, angles.front()}].push_back(std::move(t));
  }
  void AddPendingTerms() {
    for (auto& [key, terms] : pending) {
      const auto& [gi, angles] = key;
      residual_order.push_back(
          problem->AddResidualBlock(new GyroBlockResidual(std::move(terms), BlockLayout(gi), 1),
                                    nullptr, store.GyroBlock(gi), angles));
    }
    pending.clear();
  }
  GyroBlockLayout BlockLayout(int gi) { return columns->gyros[gi].BlockLayout(store.Wh(gi)); }
  // The rows of one gyro at one position (over its starts and base azimuths), stacked: they share
  // their angle block, so the stacked Jacobian has no zero angle rows for the Schur solver to
  // carry. Keyed by the angle block's address, which follows the position order (one array).
  std::map<std::pair<int, double*>, std::vector<GyroTerm>> pending;
};

// Whether every gyro is small enough to be one parameter block (JointOptions::
// max_starts_per_gyro_block); only worth it when the passport angles are estimated (else each
// gyro is a problem of its own and the per-start layout is as fast).
bool UsePerGyroBlocks(const Layout& L, const JointOptions& o) {
  if (!o.estimate_passport || L.positions.empty() || o.max_starts_per_gyro_block <= 0) return false;
  for (const GyroState& g : L.gyros)
    if (static_cast<int>(g.starts.size()) > o.max_starts_per_gyro_block) return false;
  return true;
}

// The starts whose rows are fitted with their walk covariance (JointOptions::drift_walk_deg_h_rth):
// one StartGlsResidual each, added to B; returns which rows they took. Every other row keeps its
// own WhitenedCurrentResidual (no walk, no K for its gyro, a robust loss, no sigmas or times, a
// start longer than kMaxWalkBlockRows).
std::vector<bool> AddStartGlsBlocks(const MeasurementSet& set, const Layout& L, const Site& site,
                                    const JointOptions& o, BuiltProblem* B) {
  std::vector<bool> taken(L.rows.size(), false);
  if (!(o.drift_walk_deg_h_rth > 0.0) || o.loss != JointLoss::kNone || !L.has_sigmas ||
      !HasDwellTimes(set))
    return taken;
  const Eigen::Vector3d w_g = site.EarthRate_g_deg_h();
  for (size_t gi = 0; gi < L.gyros.size(); ++gi) {
    const GyroState& g = L.gyros[gi];
    const auto K = o.walk_K_deg_h_mA.find(g.id);
    if (K == o.walk_K_deg_h_mA.end()) continue;
    std::vector<std::vector<int>> rows_of_start(g.starts.size());
    for (int r : g.rows) rows_of_start[L.rows[r].start].push_back(r);
    for (size_t s = 0; s < g.starts.size(); ++s) {
      const std::vector<int>& rows = rows_of_start[s];
      if (rows.size() < 2 || rows.size() > static_cast<size_t>(kMaxWalkBlockRows)) continue;
      Eigen::MatrixXd C = StartWalkCovariance_mA2(set, rows, K->second, o.drift_walk_deg_h_rth);
      for (size_t k = 0; k < rows.size(); ++k)
        C.diagonal().segment<2>(2 * k) += set.rows[rows[k]].sigma_J_mA->cwiseAbs2();
      const Eigen::LLT<Eigen::MatrixXd> llt(C);
      if (llt.info() != Eigen::Success) continue;
      const Eigen::MatrixXd L_inv =
          llt.matrixL().solve(Eigen::MatrixXd::Identity(C.rows(), C.cols()));
      std::vector<NominalRow> nominal;
      std::vector<Eigen::Vector2d> J;
      std::vector<int> position_of_row;
      std::map<int, int> local;  // layout position -> the start's position index
      std::vector<double*> angle_blocks;
      for (int r : rows) {
        const RowIndex& ri = L.rows[r];
        auto [it, added] = local.emplace(ri.position, static_cast<int>(local.size()));
        if (added) angle_blocks.push_back(B->store.Angles(ri.position));
        position_of_row.push_back(it->second);
        nominal.push_back(NominalRowOf(SetPositionOf(set.rows[r]), w_g));
        J.push_back(set.rows[r].J_mA);
        taken[r] = true;
      }
      B->AddMeasurement(
          static_cast<int>(gi), static_cast<int>(s),
          new StartGlsResidual(std::move(nominal), std::move(J), std::move(position_of_row),
                               static_cast<int>(local.size()), L_inv),
          nullptr, angle_blocks);
      B->data_residuals += 2 * static_cast<int>(rows.size());
      ++B->gls_starts;
    }
  }
  return taken;
}

// Every row not in a GLS block: its own whitened current residual, weighted by its sigma
// columns or, without them, by the common noise level.
void AddRowResiduals(const MeasurementSet& set, const Layout& L, const Site& site,
                     const JointOptions& o, double noise_level_mA, const std::vector<bool>& in_gls,
                     BuiltProblem* B) {
  const Eigen::Vector3d w_g = site.EarthRate_g_deg_h();
  for (size_t r = 0; r < L.rows.size(); ++r) {
    if (in_gls[r]) continue;
    const RowIndex& ri = L.rows[r];
    const MeasurementRow& row = set.rows[r];
    const Eigen::Vector2d inv_sigma = row.sigma_J_mA
                                          ? Eigen::Vector2d(row.sigma_J_mA->cwiseInverse())
                                          : Eigen::Vector2d::Constant(1.0 / noise_level_mA);
    ceres::LossFunction* loss = nullptr;
    if (o.loss == JointLoss::kHuber) loss = new ceres::HuberLoss(o.loss_scale);
    if (o.loss == JointLoss::kCauchy) loss = new ceres::CauchyLoss(o.loss_scale);
    B->AddMeasurement(ri.gyro, ri.start,
                      WhitenedCurrentResidual::Create(SetPositionOf(row), w_g, row.J_mA, inv_sigma),
                      loss, {B->store.Angles(ri.position)});
    B->data_residuals += 2;
  }
}

// The variable blocks in column order (ColumnLayout): each gyro's one block, or its scale,
// gdrift, wh and every start's w0; then the angles. Held blocks are made constant.
void AddVariableBlocks(const Layout& L, BuiltProblem* B) {
  const ColumnLayout& columns = *B->columns;
  for (size_t g = 0; g < L.gyros.size(); ++g) {
    const GyroColumns& c = columns.gyros[g];
    const int gi = static_cast<int>(g);
    if (B->per_gyro) {
      B->AddVariableBlock(B->store.GyroBlock(gi), c.begin, true);
      continue;
    }
    B->AddVariableBlock(B->store.Scale(gi), c.scale, false);
    B->AddVariableBlock(B->store.GDrift(gi), c.gdrift, false);
    if (c.wh >= 0)
      B->AddVariableBlock(B->store.Wh(gi), c.wh, false);
    else
      B->problem->SetParameterBlockConstant(B->store.Wh(gi));
    for (size_t s = 0; s < c.w0.size(); ++s)
      B->AddVariableBlock(B->store.W0(gi, static_cast<int>(s)), c.w0[s], true);
  }
  for (size_t p = 0; p < L.positions.size(); ++p) {
    double* angles = B->store.Angles(static_cast<int>(p));
    if (columns.angles.empty())
      B->problem->SetParameterBlockConstant(angles);
    else
      B->AddVariableBlock(angles, columns.angles[p], false);
  }
  if (B->next_column != columns.size())
    throw std::logic_error("joint fit: the parameter blocks do not cover every column");
}

// With the passport estimated: a prior residual per angle with a passport sigma, and the inner
// constraints of L.gauges (last, so that they are the Jacobian's last rows).
void AddPassportTerms(const Layout& L, const JointOptions& o, BuiltProblem* B) {
  if (!o.estimate_passport) return;
  std::vector<double*> angle_blocks;
  for (size_t p = 0; p < L.positions.size(); ++p) {
    const PositionState& P = L.positions[p];
    double* angles = B->store.Angles(static_cast<int>(p));
    angle_blocks.push_back(angles);
    for (int k = 0; k < kAngleSize; ++k) {
      if (!P.prior_sigma_rad[k]) continue;
      B->residual_order.push_back(B->problem->AddResidualBlock(
          new AnglePriorResidual(k, P.prior_rad[k], *P.prior_sigma_rad[k]), nullptr, angles));
      ++B->priors;
    }
  }
  if (angle_blocks.empty()) return;
  for (const Layout::Gauge& g : L.gauges) {
    B->residual_order.push_back(B->problem->AddResidualBlock(
        new AngleGaugeResidual(g.weights, g.value_rad, o.gauge_sigma_rad), nullptr, angle_blocks));
    ++B->gauge;
  }
}

// One Ceres problem over every row at the layout's current values; rows without sigma columns
// weighted by `noise_level_mA`.
std::unique_ptr<BuiltProblem> Build(const MeasurementSet& set, const Layout& L,
                                    const ColumnLayout& columns, const Site& site,
                                    const JointOptions& o, double noise_level_mA) {
  auto B = std::make_unique<BuiltProblem>(columns, L);
  B->per_gyro = UsePerGyroBlocks(L, o);
  const std::vector<bool> in_gls = AddStartGlsBlocks(set, L, site, o, B.get());
  AddRowResiduals(set, L, site, o, noise_level_mA, in_gls, B.get());
  B->AddPendingTerms();
  AddVariableBlocks(L, B.get());
  AddPassportTerms(L, o, B.get());
  return B;
}

ceres::Solver::Summary Solve(BuiltProblem* B, const JointOptions& o) {
  ceres::Solver::Options so;
  so.max_num_iterations = o.max_iterations;
  // One thread, whatever JointOptions::num_threads says: with more, Ceres sums in an order that
  // depends on scheduling (the evaluator adds each thread's share of the cost and gradient, the
  // Schur eliminator adds every gyro's contribution to the reduced system under a lock as the
  // threads arrive), so the last digits of the answer would change from run to run and with the
  // thread count (docs/joint.md, "Deterministic results").
  so.num_threads = 1;
  so.logging_type = ceres::SILENT;
  so.minimizer_progress_to_stdout = false;
  // The problem is nearly linear from the rate-space starting values, so Gauss-Newton steps are
  // accepted at once: a large initial trust region saves the LM warm-up iterations. Stopping
  // at a relative step of 1e-11 keeps every parameter far below 1e-9 relative (the analytic
  // agreement test) without chasing round-off in the cost.
  so.initial_trust_region_radius = 1e10;
  so.function_tolerance = 1e-13;
  so.gradient_tolerance = 1e-14;
  so.parameter_tolerance = 1e-11;
  // Eliminate the per-start drifts first (every residual has exactly one w0 block, so they form
  // an independent set) or, with one block per gyro, each gyro whole; the reduced system over
  // what is left (the gyro blocks, if not eliminated, and the shared angles) is an arrow,
  // factored sparsely: linear in the number of gyros. Small reduced systems are cheaper dense.
  auto* ordering = new ceres::ParameterBlockOrdering;
  for (double* b : B->eliminated_blocks) ordering->AddElementToGroup(b, 0);
  int reduced = 0;
  for (double* b : B->reduced_blocks) {
    ordering->AddElementToGroup(b, 1);
    reduced += B->problem->ParameterBlockSize(b);
  }
  so.linear_solver_ordering.reset(ordering);
  if (reduced <= 200 || !ceres::IsSparseLinearAlgebraLibraryTypeAvailable(ceres::SUITE_SPARSE)) {
    so.linear_solver_type = ceres::DENSE_SCHUR;
  } else {
    so.linear_solver_type = ceres::SPARSE_SCHUR;
    so.sparse_linear_algebra_library_type = ceres::SUITE_SPARSE;
  }
  ceres::Solver::Summary summary;
  ceres::Solve(so, B->problem.get(), &summary);
  if (!summary.IsSolutionUsable())
    ThrowUnanswerable("joint.solver", "the joint fit failed: " + summary.message);
  return summary;
}

// The null space of a badly planned fit has many directions, and any basis of it is arbitrary;
// so the message first names every parameter the unobservable subspace touches, then the
// directions themselves (the first 12).
std::string DescribeDirections(const std::vector<UnobservableDirection>& dirs,
                               double null_threshold, const char* kind = "unobservable") {
  std::vector<std::string> involved;
  int nulls = 0;
  for (const UnobservableDirection& d : dirs) {
    if (d.relative_singular_value >= null_threshold) continue;
    ++nulls;
    for (const std::string& p : d.parameters)
      if (std::find(involved.begin(), involved.end(), p) == involved.end()) involved.push_back(p);
  }
  std::string out = fmt::format("\n  {} {} direction(s) involving {} parameter(s):", nulls, kind,
                                involved.size());
  for (const std::string& p : involved) out += " " + p;
  int shown = 0;
  for (const UnobservableDirection& d : dirs) {
    out += fmt::format("\n  direction (relative singular value {:.2g}) mixes",
                       d.relative_singular_value);
    for (size_t i = 0; i < d.parameters.size() && i < 16; ++i) out += " " + d.parameters[i];
    if (d.parameters.size() > 16) out += fmt::format(" ... ({} parameters)", d.parameters.size());
    if (++shown >= 12) {
      out += fmt::format("\n  ... {} direction(s) in all, {} of them {}, the others weak",
                         dirs.size(), nulls, kind);
      break;
    }
  }
  return out;
}

// Ceres stores each (residual, parameter block) Jacobian densely, so with one block per gyro a
// row carries explicit zeros for the other starts' w0; the analysis reads the sparsity as the
// structure (which sub-block a row touches), so they are dropped.
void DropExactZeros(ceres::CRSMatrix* J) {
  int out = 0;
  for (int r = 0; r < J->num_rows; ++r) {
    const int begin = J->rows[r], end = J->rows[r + 1];
    J->rows[r] = out;
    for (int k = begin; k < end; ++k) {
      if (J->values[k] == 0.0) continue;
      J->cols[out] = J->cols[k];
      J->values[out] = J->values[k];
      ++out;
    }
  }
  J->rows[J->num_rows] = out;
  J->cols.resize(out);
  J->values.resize(out);
}

// Current (mA) and rate (deg/h) residuals of every row at the layout's values.
struct RowResiduals {
  double current_sq_mA2 = 0.0, rate_sq_deg2_h2 = 0.0;
  int components = 0;
};
RowResiduals ComputeRowResiduals(const MeasurementSet& set, const Layout& L, const Site& site) {
  RowResiduals out;
  const Eigen::Vector3d w_g = site.EarthRate_g_deg_h();
  for (size_t r = 0; r < L.rows.size(); ++r) {
    const RowIndex& ri = L.rows[r];
    const GyroState& g = L.gyros[ri.gyro];
    const auto& ang = L.positions[ri.position].angles_rad;
    const Eigen::Matrix3d set_position_R_c_g = SetPositionOf(set.rows[r]);
    const Mat3<double> At = OrientationError(ang[0], ang[1], ang[2]) * set_position_R_c_g;
    const CaseInputs<double> in = CaseInputsOf<double>(At, w_g);
    const double* w0 = g.w0[ri.start].data();
    const Eigen::Vector2d J = PredictCurrents_mA(g.scale.data(), g.gdrift.data(), g.wh[0], w0, in);
    out.current_sq_mA2 += (J - set.rows[r].J_mA).squaredNorm();
    out.rate_sq_deg2_h2 += RateResidual_deg_h<double, double>(g.scale.data(), g.gdrift.data(),
                                                              g.wh[0], w0, in, set.rows[r].J_mA)
                               .squaredNorm();
    out.components += 2;
  }
  return out;
}

// The solved problem and what the passes learnt about the noise level.
struct Fit {
  std::unique_ptr<BuiltProblem> problem;
  ceres::Solver::Summary summary;
  int iterations = 0, dof = 0;
  double noise_mA = 0.0;      // the estimated common noise level (no sigma columns), mA
  double sigma_factor = 1.0;  // the analysis' sigmas times this are the reported ones
  // What the result needs of the problem once it is gone (ReleaseProblem).
  int gauge = 0, gls_starts = 0;
  // The problem's memory (its residual blocks: a few hundred bytes a row) goes before the
  // analysis of its Jacobian needs its own.
  void ReleaseProblem() {
    gauge = problem->gauge;
    gls_starts = problem->gls_starts;
    problem.reset();
  }
};

// Solve. Without sigma columns the rows are weighted by one noise level s estimated from the
// residuals, s^2 = sum |J^ - J|^2 / dof; with priors the weight moves the solution, so solve
// again until s settles (without priors the first pass is final and only the scale changes).
// Leaves the solution in L.
Fit SolveWithNoiseLevel(const MeasurementSet& set, const ColumnLayout& columns, const Site& site,
                        const JointOptions& o, Layout* L) {
  double j_size_mA = 0.0;
  for (const MeasurementRow& row : set.rows)
    j_size_mA = std::max(j_size_mA, row.J_mA.cwiseAbs().maxCoeff());
  Fit fit;
  double noise_used_mA = 1.0;
  const int passes = L->has_sigmas ? 1 : o.noise_level_passes;
  for (int pass = 0; pass < passes; ++pass) {
    fit.problem = Build(set, *L, columns, site, o, noise_used_mA);
    BuiltProblem& B = *fit.problem;
    fit.summary = Solve(&B, o);
    B.store.Unpack(L);
    fit.iterations += static_cast<int>(fit.summary.iterations.size()) - 1;
    fit.dof = B.data_residuals + B.priors + B.gauge - columns.size();
    if (L->has_sigmas || fit.dof <= 0) break;
    fit.noise_mA = std::sqrt(ComputeRowResiduals(set, *L, site).current_sq_mA2 / fit.dof);
    const double next = std::max(fit.noise_mA, 1e-12 * j_size_mA + 1e-300);
    if (B.priors == 0 || std::abs(next / noise_used_mA - 1.0) < 1e-3 || pass + 1 == passes) {
      fit.sigma_factor = fit.noise_mA / noise_used_mA;
      break;
    }
    noise_used_mA = next;
  }
  return fit;
}

// The Jacobian at the solution (columns in ColumnLayout order, rows in B.residual_order) and the
// cost. Without a loss, one pass over the residual blocks gives both. With one, Ceres' Evaluate:
// the Jacobian with the loss's reweighting (what the fit saw), the cost without it (chi2 is of
// the whitened residuals themselves).
ceres::CRSMatrix JacobianAtSolution(BuiltProblem* B, double* cost) {
  ceres::CRSMatrix jacobian;
  if (EvaluateSparseJacobian(*B->problem, B->residual_order, B->variable_blocks, cost, &jacobian))
    return jacobian;
  ceres::Problem::EvaluateOptions eo;
  eo.parameter_blocks = B->variable_blocks;
  eo.residual_blocks = B->residual_order;
  eo.num_threads = 1;  // the cost summed in a fixed order, as in Solve
  B->problem->Evaluate(eo, cost, nullptr, nullptr, &jacobian);
  eo.apply_loss_function = false;
  B->problem->Evaluate(eo, cost, nullptr, nullptr, nullptr);
  DropExactZeros(&jacobian);
  return jacobian;
}

// Sigmas and directions from the Jacobian (observability.h); the gauge row, when present, is a
// constraint row: it takes part in the factorisation but not in the column norms.
// `significant_weight`: which columns a direction names (ArrowAnalysisOptions; 0: every one).
JacobianAnalysis Analyse(const ceres::CRSMatrix& jacobian, const ColumnLayout& columns, int gauges,
                         const JointOptions& o,
                         double significant_weight = ArrowAnalysisOptions{}.significant_weight) {
  ArrowAnalysisOptions ao;
  ao.null_threshold = o.null_threshold;
  ao.near_threshold = o.near_threshold;
  ao.significant_weight = significant_weight;
  ao.num_threads = o.num_threads;
  std::vector<int> constraint_rows;
  for (int k = 0; k < gauges; ++k) constraint_rows.push_back(jacobian.num_rows - gauges + k);
  return AnalyzeArrowJacobian(jacobian, columns.Partition(), ao, constraint_rows);
}

// Inner constraints fix what the data do not give, so that priors are physics and not a
// numerical crutch (docs/physics.md section 11, "Gauge"):
//   the stand's common rotation about case z, never seen: mean gamma = 0 when no gamma has a
//   prior;
//   the tilt common to the positions of one start (mean alpha, mean beta over the labels the
//   start visits), which the start's w0 absorbs exactly at the ideal stand and almost exactly
//   near it (four azimuths: relative singular values ~2e-4 at the answer). Without a prior the
//   cost is flat along them out to large angles and Levenberg-Marquardt crawls.
// The tilts are held at their starting values only when the Jacobian at the starting values
// says that they, and nothing else, are what the data lack: every direction below
// JointOptions::near_threshold lies in their span (a plan that leaves more undetermined is
// reported unobservable as it is), and each held tilt lies in the span of those directions (a
// tilt the plan does see stays free).
void ChooseGauges(const MeasurementSet& set, const ColumnLayout& columns, const Site& site,
                  const JointOptions& o, Layout* L) {
  const int P = static_cast<int>(L->positions.size());
  if (P == 0) return;
  const int A = kAngleSize * P;
  bool gamma_prior = false;
  for (const PositionState& Q : L->positions)
    gamma_prior = gamma_prior || Q.prior_sigma_rad[kGamma].has_value();
  auto gauge_of = [&](const Eigen::VectorXd& w) {
    Layout::Gauge g;
    g.weights.assign(P, {0.0, 0.0, 0.0});
    for (int p = 0; p < P; ++p)
      for (int k = 0; k < kAngleSize; ++k) {
        g.weights[p][k] = w[kAngleSize * p + k];
        g.value_rad += g.weights[p][k] * L->positions[p].angles_rad[k];
      }
    return g;
  };
  if (!gamma_prior) {
    // As the mean itself (1/N each): the gauge's sigma is that of the mean (gauge_sigma_rad).
    Eigen::VectorXd mean_gamma = Eigen::VectorXd::Zero(A);
    for (int p = 0; p < P; ++p) mean_gamma[kAngleSize * p + kGamma] = 1.0 / P;
    L->gauges.push_back(gauge_of(mean_gamma));
  }
  // The candidates: per distinct set of labels a start visits, its mean alpha and mean beta,
  // where no label of the set has a prior on that component.
  std::set<std::set<int>> groups;
  {
    std::map<std::pair<int, int>, std::set<int>> by_start;
    for (const RowIndex& r : L->rows) by_start[{r.gyro, r.start}].insert(r.position);
    for (const auto& [key, labels] : by_start) groups.insert(labels);
  }
  std::vector<Eigen::VectorXd> candidates;
  for (const std::set<int>& g : groups)
    for (int k : {kAlpha, kBeta}) {
      bool prior = false;
      Eigen::VectorXd c = Eigen::VectorXd::Zero(A);
      for (int p : g) {
        prior = prior || L->positions[p].prior_sigma_rad[k].has_value();
        c[kAngleSize * p + k] = 1.0;
      }
      if (!prior) candidates.push_back(c.normalized());
    }
  if (candidates.empty()) return;
  std::unique_ptr<BuiltProblem> B = Build(set, *L, columns, site, o, 1.0);
  double cost = 0.0;
  const ceres::CRSMatrix J = JacobianAtSolution(B.get(), &cost);
  const int gauge = B->gauge;
  B.reset();  // before the analysis needs its memory
  // Column norms of the data rows (the analysis' scaling), to bring its directions back.
  Eigen::VectorXd norm2 = Eigen::VectorXd::Zero(J.num_cols);
  for (int r = 0; r < J.num_rows - gauge; ++r)
    for (int k = J.rows[r]; k < J.rows[r + 1]; ++k) norm2[J.cols[k]] += J.values[k] * J.values[k];
  // Every column of each direction, for its full angle part.
  const JacobianAnalysis an = Analyse(J, columns, gauge, o, /*significant_weight=*/0.0);
  std::vector<Eigen::VectorXd> lacking;  // angle parts of the directions below near_threshold
  for (const JacobianDirection& d : an.directions) {
    if (d.relative_singular_value >= o.near_threshold) continue;
    Eigen::VectorXd w = Eigen::VectorXd::Zero(A);
    for (size_t i = 0; i < d.columns.size(); ++i) {
      const int c = d.columns[i];
      const double v = norm2[c] > 0 ? d.weights[i] / std::sqrt(norm2[c]) : 0.0;
      for (int p = 0; p < P; ++p)
        if (c >= columns.angles[p] && c < columns.angles[p] + kAngleSize)
          w[kAngleSize * p + (c - columns.angles[p])] = v;
    }
    // A direction without an angle part (a gyro parameter the plan cannot see) is not a tilt.
    if (w.norm() == 0.0) return;
    lacking.push_back(w.normalized());
  }
  if (lacking.empty()) return;
  auto span_residual = [](const std::vector<Eigen::VectorXd>& basis, const Eigen::VectorXd& v) {
    Eigen::MatrixXd M(v.size(), basis.size());
    for (size_t j = 0; j < basis.size(); ++j) M.col(j) = basis[j];
    const Eigen::VectorXd x = M.colPivHouseholderQr().solve(v);
    return (v - M * x).norm() / v.norm();
  };
  std::vector<Eigen::VectorXd> held;
  for (const Eigen::VectorXd& c : candidates)
    if (span_residual(lacking, c) < 0.1) held.push_back(c);
  if (held.empty()) return;
  for (const Eigen::VectorXd& d : lacking)
    if (span_residual(held, d) >= 0.1) return;
  for (const Eigen::VectorXd& c : held) L->gauges.push_back(gauge_of(c));
}

// The analysis' directions in parameter names.
std::vector<UnobservableDirection> NamedDirections(const JacobianAnalysis& an,
                                                   const ColumnLayout& columns) {
  std::vector<UnobservableDirection> out;
  for (const JacobianDirection& d : an.directions) {
    UnobservableDirection u;
    for (int c : d.columns) u.parameters.push_back(columns.Name(c));
    u.weights = d.weights;
    u.relative_singular_value = d.relative_singular_value;
    out.push_back(u);
  }
  return out;
}

std::string SourceName(const MeasurementSet& set) {
  return set.source.empty() ? "joint fit" : set.source;
}

// A null direction is not an answer unless JointOptions::allow_unobservable: exit 3 naming the
// directions and the request fields that would help.
void ThrowIfUnobservable(const MeasurementSet& set, const JacobianAnalysis& an,
                         const std::vector<UnobservableDirection>& named, const JointOptions& o) {
  bool any_null = false;
  for (const JacobianDirection& d : an.directions) any_null = any_null || d.null;
  if (!any_null || o.allow_unobservable) return;
  std::string remedies;
  for (const Remedy& r : o.unobservable_remedies)
    remedies += ", or " + RequestField(r.field, r.value);
  ThrowUnanswerable(
      "joint.unobservable",
      fmt::format("{}: the data cannot determine every requested parameter (Jacobian rank {} "
                  "of {}); add positions, base azimuths or passport priors{}; the directions:{}",
                  SourceName(set), an.rank, an.columns, remedies,
                  DescribeDirections(named, o.null_threshold)),
      Reason::kUnobservable, {}, o.unobservable_remedies);
}

// A fit that ran out of iterations is not an answer (docs/formats.md: divergence is exit 3),
// with or without allow_unobservable (which admits unobservable directions in a converged fit
// only). It happens where weak directions make the cost nearly flat; they are named.
void ThrowIfNotConverged(const MeasurementSet& set, const Fit& fit, const JacobianAnalysis& an,
                         const std::vector<UnobservableDirection>& named, const JointOptions& o) {
  if (fit.summary.termination_type == ceres::CONVERGENCE) return;
  bool weak = false;
  for (const UnobservableDirection& d : named)
    weak = weak || d.relative_singular_value < o.near_threshold;
  ThrowUnanswerable(
      "joint.no-convergence",
      fmt::format("{}: the joint fit did not converge ({} after {} iterations; Jacobian rank {} "
                  "of {}): {}",
                  SourceName(set), ceres::TerminationTypeToString(fit.summary.termination_type),
                  fit.iterations, an.rank, an.columns,
                  weak ? "the cost is nearly flat along weak directions; add priors (" +
                             RequestField("level_prior_arcsec") + "), positions or base azimuths:" +
                             DescribeDirections(named, o.near_threshold, "weak")
                       : std::string("every direction is determined, so look for gross errors "
                                     "in the rows (a robust loss on them, a wrong sign or "
                                     "label) or a starting point far from the answer")),
      Reason::kDiverged, {},
      weak ? std::vector<Remedy>{{"level_prior_arcsec", ""}} : std::vector<Remedy>{});
}

// Every estimate with its sigma, read from the columns the layout gave it. Sigmas are known with
// sigma columns, or when the residuals leave degrees of freedom for the noise level.
void FillEstimates(const Layout& L, const ColumnLayout& columns, const JacobianAnalysis& an,
                   const Fit& fit, CalibrationResult* res) {
  const bool sigmas_known = L.has_sigmas || fit.dof > 0;
  auto estimate = [&](double value, int column, double unit_scale) {
    Estimate e;
    e.value = value * unit_scale;
    if (sigmas_known && an.sigma[column])
      e.sigma = *an.sigma[column] * fit.sigma_factor * unit_scale;
    return e;
  };
  for (size_t gi = 0; gi < L.gyros.size(); ++gi) {
    const GyroState& g = L.gyros[gi];
    const GyroColumns& c = columns.gyros[gi];
    GyroCalibration gc;
    gc.id = g.id;
    for (int k = 0; k < kScaleSize; ++k)
      gc.parameters[GyroParameterAt(Block::kScale, k).name] =
          estimate(g.scale[k], c.scale + k, 1.0);
    for (int k = 0; k < kGDriftSize; ++k)
      gc.parameters[GyroParameterAt(Block::kGDrift, k).name] =
          estimate(g.gdrift[k], c.gdrift + k, 1.0);
    Estimate wh;
    wh.fitted = false;
    gc.parameters[GyroParameterAt(Block::kAniso, 0).name] =
        c.wh >= 0 ? estimate(g.wh[0], c.wh, 1.0) : wh;
    for (size_t s = 0; s < g.starts.size(); ++s) {
      std::array<Estimate, kStartDriftSize>& w0 = gc.drift_deg_h[g.starts[s]];
      for (int k = 0; k < kStartDriftSize; ++k) w0[k] = estimate(g.w0[s][k], c.w0[s] + k, 1.0);
    }
    res->gyros.push_back(std::move(gc));
  }
  if (columns.angles.empty()) return;
  std::map<std::string, std::array<Estimate, kAngleSize>> angles;
  for (size_t p = 0; p < L.positions.size(); ++p) {
    const PositionState& P = L.positions[p];
    for (int k = 0; k < kAngleSize; ++k)
      angles[P.label][k] = estimate(P.angles_rad[k], columns.angles[p] + k, kRadToDeg);
    res->passport_labels.push_back(P.label);
  }
  res->passport_deg = angles;
  if (sigmas_known)
    res->passport_covariance_rad2 = an.shared_covariance * (fit.sigma_factor * fit.sigma_factor);
}

// The first inner constraint is the mean gamma (ChooseGauges adds it first, 1/N on each gamma).
bool IsMeanGamma(const Layout& L) {
  if (L.gauges.empty()) return false;
  for (const auto& w : L.gauges.front().weights)
    if (w[kAlpha] != 0.0 || w[kBeta] != 0.0 || w[kGamma] == 0.0) return false;
  return true;
}

// The fit's figures and how it was computed.
void FillFitSummary(const MeasurementSet& set, const Layout& L, const Site& site, const Fit& fit,
                    double cost, const JointOptions& o, CalibrationResult* res) {
  const RowResiduals rr = ComputeRowResiduals(set, L, site);
  res->residual_rms_deg_h = std::sqrt(rr.rate_sq_deg2_h2 / rr.components);
  res->dof = fit.dof;
  if (L.has_sigmas) res->chi2 = 2.0 * cost;
  FitDetails& d = res->details;
  d.iterations = fit.iterations;
  d.linear_solver = ceres::LinearSolverTypeToString(fit.summary.linear_solver_type_used);
  d.termination = ceres::TerminationTypeToString(fit.summary.termination_type);
  if (!L.has_sigmas) d.noise_level_mA = fit.noise_mA;
  if (o.estimate_passport) {
    for (const Layout::Gauge& g : L.gauges) {
      InnerConstraint c;
      c.value_rad = g.value_rad;
      for (size_t p = 0; p < L.positions.size(); ++p)
        c.weights[L.positions[p].label] = g.weights[p];
      d.inner_constraints.push_back(c);
    }
    const bool mean_gamma = IsMeanGamma(L);
    const size_t tilts = L.gauges.size() - (mean_gamma ? 1 : 0);
    std::string text = mean_gamma ? "mean gamma = 0" : "";
    if (tilts)
      text += fmt::format("{}{} tilt(s) common to a start's positions held at their start",
                          text.empty() ? "" : ", ", tilts);
    d.gauge = text.empty() ? "priors" : text;
  }
  if (fit.gls_starts) d.walk_covariance_starts = fit.gls_starts;
  if (o.loss != JointLoss::kNone) d.loss = o.loss == JointLoss::kHuber ? "huber" : "cauchy";
}

}  // namespace

CalibrationResult JointCalibration(const MeasurementSet& set, const StandPassport& passport,
                                   const Site& site, const JointOptions& o) {
  o.Validate();
  if (set.rows.empty()) ThrowBadInput("joint.empty", set.source + ": no measurement rows");
  ValidateMeasurementSet(set);
  Layout L = StartingLayout(set, passport, site, o);
  const ColumnLayout columns = ColumnsOf(L, o);
  if (o.estimate_passport) ChooseGauges(set, columns, site, o, &L);
  Fit fit = SolveWithNoiseLevel(set, columns, site, o, &L);
  double cost = 0.0;
  JacobianAnalysis an;
  {
    const ceres::CRSMatrix jacobian = JacobianAtSolution(fit.problem.get(), &cost);
    fit.ReleaseProblem();
    an = Analyse(jacobian, columns, fit.gauge, o);
  }  // the Jacobian goes before the estimates are filled in

  CalibrationResult res;
  res.method = Method::kJoint;
  res.rank = an.rank;
  res.parameter_count = an.columns;
  res.unobservable = NamedDirections(an, columns);
  try {
    ThrowIfUnobservable(set, an, res.unobservable, o);
    ThrowIfNotConverged(set, fit, an, res.unobservable, o);
  } catch (const Error& e) {
    // The likely cause when the rows do not fit as labelled: a fault of the stand's geometry.
    if (!L.has_sigmas) throw;
    GeometryDiagnosisInput diagnosis(set, passport, site, o);
    diagnosis.original = Misfit{2.0 * cost, fit.dof + an.columns - an.rank};
    throw WithGeometryDiagnosis(e, diagnosis);
  }
  FillEstimates(L, columns, an, fit, &res);
  FillFitSummary(set, L, site, fit, cost, o, &res);
  return res;
}

}  // namespace dtg
