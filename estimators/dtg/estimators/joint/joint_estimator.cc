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
#include <algorithm>
#include <cmath>
#include <map>
#include <memory>
#include <unordered_map>

#include "dtg/error.h"
#include "dtg/estimators/consistency/drift_walk.h"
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

// The column names of a parameter block in its layout order, from the parameter table, with a
// suffix such as "[s1]" or "[1A]".
std::vector<std::string> BlockColumnNames(Block block, int size, const std::string& suffix) {
  std::vector<std::string> names;
  for (int i = 0; i < size; ++i) {
    const char* name = block == Block::kStartDrift ? kStartDriftTable[i].name
                       : block == Block::kAngles   ? kAngleTable[i].name
                                                   : GyroParameterAt(block, i).name;
    names.push_back(name + suffix);
  }
  return names;
}

struct GyroState {
  std::string id;
  std::array<double, kScaleSize> scale{};
  std::array<double, kGDriftSize> gdrift{};
  std::array<double, 1> wh{};
  std::vector<std::string> starts;
  std::unordered_map<std::string, int> start_index;
  std::vector<std::array<double, kStartDriftSize>> w0;
  std::vector<int> rows;
  // The per-gyro parameter block when the layout has one (BuiltProblem::per_gyro): scale,
  // gdrift, wh if fitted, then every start's w0; copied from and back to the fields above.
  std::vector<double> block;
  GyroBlockLayout LayoutOf(bool fit_wh) const {
    GyroBlockLayout l;
    l.wh_offset = fit_wh ? kScaleSize + kGDriftSize : -1;
    l.w0_begin = kScaleSize + kGDriftSize + (fit_wh ? 1 : 0);
    l.size = l.w0_begin + kStartDriftSize * static_cast<int>(starts.size());
    l.held_wh = wh.data();
    return l;
  }
  void Pack(bool fit_wh) {
    const GyroBlockLayout l = LayoutOf(fit_wh);
    block.assign(l.size, 0.0);
    std::copy(scale.begin(), scale.end(), block.begin());
    std::copy(gdrift.begin(), gdrift.end(), block.begin() + kScaleSize);
    if (fit_wh) block[l.wh_offset] = wh[0];
    for (size_t s = 0; s < starts.size(); ++s)
      std::copy(w0[s].begin(), w0[s].end(), block.begin() + l.w0_begin + kStartDriftSize * s);
  }
  void Unpack(bool fit_wh) {
    const GyroBlockLayout l = LayoutOf(fit_wh);
    std::copy(block.begin(), block.begin() + kScaleSize, scale.begin());
    std::copy(block.begin() + kScaleSize, block.begin() + kScaleSize + kGDriftSize, gdrift.begin());
    if (fit_wh) wh[0] = block[l.wh_offset];
    for (size_t s = 0; s < starts.size(); ++s)
      std::copy_n(block.begin() + l.w0_begin + kStartDriftSize * s, kStartDriftSize, w0[s].begin());
  }
};

struct PositionState {
  std::string label;
  std::array<double, kAngleSize> angles_rad{};
  std::array<std::optional<double>, kAngleSize> prior_sigma_rad{};
  std::array<double, kAngleSize> prior_rad{};
};

struct RowIndex {
  int gyro = 0, start = 0, position = 0;
  Eigen::Matrix3d set_position_R_c_g;  // A(theta, phi) R3(psi)
};

struct Layout {
  std::vector<GyroState> gyros;
  std::vector<PositionState> positions;
  std::vector<RowIndex> rows;
  bool has_sigmas = false;
};

Layout MakeLayout(const MeasurementSet& set, const StandPassport& passport) {
  Layout L;
  std::unordered_map<std::string, int> gyro_index, position_index;
  L.has_sigmas = !set.rows.empty() && set.rows.front().sigma_J_mA.has_value();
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
    ri.set_position_R_c_g = SetPosition(row.theta_deg * kDegToRad, row.phi_deg * kDegToRad) *
                            R3(row.base_azimuth_deg * kDegToRad);
    g.rows.push_back(static_cast<int>(L.rows.size()));
    L.rows.push_back(ri);
  }
  return L;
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

struct BuiltProblem {
  std::unique_ptr<ceres::Problem> problem;
  std::vector<double*> variable_blocks;  // in column order of the analysis
  ArrowPartition partition;
  std::vector<std::string> column_names;
  int priors = 0, gauge = 0, data_residuals = 0;
  int gls_starts = 0;                                  // starts fitted with their walk covariance
  std::vector<ceres::ResidualBlockId> residual_order;  // the gauge, when present, last
  // Schur ordering: the blocks eliminated first (each start's w0, or each gyro's whole block
  // when per_gyro) and the rest (the gyro parameters unless per_gyro, the passport angles).
  std::vector<double*> eliminated_blocks;
  std::vector<double*> reduced_blocks;
  bool per_gyro = false;
  bool fit_wh = false;
  // A measurement term of gyro gi's start s over `angles`; `inner` takes (scale, gdrift, wh, w0,
  // angles...). Per start: one residual block. Per gyro: the terms of a gyro over one angle block
  // wait in `pending` to become one residual block (AddPendingTerms), unless the term has a loss
  // (which acts on a residual block's whole norm) or several angle blocks (a start's GLS term),
  // then it is a block of its own.
  void AddMeasurement(std::vector<GyroState>& gyros, int gi, int s, ceres::CostFunction* inner,
                      ceres::LossFunction* loss, const std::vector<double*>& angles) {
    GyroState& g = gyros[gi];
    if (!per_gyro) {
      std::vector<double*> blocks = {g.scale.data(), g.gdrift.data(), g.wh.data(), g.w0[s].data()};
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
      std::vector<double*> blocks = {g.block.data()};
      blocks.insert(blocks.end(), angles.begin(), angles.end());
      residual_order.push_back(
          problem->AddResidualBlock(new GyroBlockResidual(std::move(one), g.LayoutOf(fit_wh),
                                                          static_cast<int>(angles.size())),
                                    loss, blocks));
      return;
    }
    pending[{gi, angles.front()}].push_back(std::move(t));
  }
  void AddPendingTerms(std::vector<GyroState>& gyros) {
    for (auto& [key, terms] : pending) {
      const auto& [gi, angles] = key;
      residual_order.push_back(problem->AddResidualBlock(
          new GyroBlockResidual(std::move(terms), gyros[gi].LayoutOf(fit_wh), 1), nullptr,
          gyros[gi].block.data(), angles));
    }
    pending.clear();
  }
  // The rows of one gyro at one position (over its starts and base azimuths), stacked: they share
  // their angle block, so the stacked Jacobian has no zero angle rows for the Schur solver to
  // carry.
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
std::vector<bool> AddStartGlsBlocks(const MeasurementSet& set, Layout& L, const Site& site,
                                    const JointOptions& o, BuiltProblem* B) {
  std::vector<bool> taken(L.rows.size(), false);
  if (!(o.drift_walk_deg_h_rth > 0.0) || o.loss != JointLoss::kNone || !L.has_sigmas ||
      !HasDwellTimes(set))
    return taken;
  const Eigen::Vector3d w_g = site.EarthRate_g_deg_h();
  for (GyroState& g : L.gyros) {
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
        if (added) angle_blocks.push_back(L.positions[ri.position].angles_rad.data());
        position_of_row.push_back(it->second);
        nominal.push_back(NominalRowOf(ri.set_position_R_c_g, w_g));
        J.push_back(set.rows[r].J_mA);
        taken[r] = true;
      }
      B->AddMeasurement(
          L.gyros, static_cast<int>(&g - L.gyros.data()), static_cast<int>(s),
          new StartGlsResidual(std::move(nominal), std::move(J), std::move(position_of_row),
                               static_cast<int>(local.size()), L_inv),
          nullptr, angle_blocks);
      B->data_residuals += 2 * static_cast<int>(rows.size());
      ++B->gls_starts;
    }
  }
  return taken;
}

BuiltProblem Build(const MeasurementSet& set, Layout* L, const Site& site, const JointOptions& o,
                   double noise_level_mA) {
  BuiltProblem B;
  ceres::Problem::Options po;
  po.enable_fast_removal = false;
  B.problem = std::make_unique<ceres::Problem>(po);
  ceres::Problem& P = *B.problem;
  const Eigen::Vector3d w_g = site.EarthRate_g_deg_h();
  const bool many_gyros = L->gyros.size() > 1;
  B.fit_wh = o.fit_wh;
  B.per_gyro = UsePerGyroBlocks(*L, o);
  if (B.per_gyro)
    for (GyroState& g : L->gyros) g.Pack(o.fit_wh);
  const std::vector<bool> in_gls = AddStartGlsBlocks(set, *L, site, o, &B);
  for (size_t r = 0; r < L->rows.size(); ++r) {
    if (in_gls[r]) continue;
    const RowIndex& ri = L->rows[r];
    const MeasurementRow& row = set.rows[r];
    const Eigen::Vector2d inv_sigma = row.sigma_J_mA
                                          ? Eigen::Vector2d(row.sigma_J_mA->cwiseInverse())
                                          : Eigen::Vector2d::Constant(1.0 / noise_level_mA);
    ceres::LossFunction* loss = nullptr;
    if (o.loss == JointLoss::kHuber) loss = new ceres::HuberLoss(o.loss_scale);
    if (o.loss == JointLoss::kCauchy) loss = new ceres::CauchyLoss(o.loss_scale);
    B.AddMeasurement(
        L->gyros, ri.gyro, ri.start,
        WhitenedCurrentResidual::Create(ri.set_position_R_c_g, w_g, row.J_mA, inv_sigma), loss,
        {L->positions[ri.position].angles_rad.data()});
    B.data_residuals += 2;
  }
  B.AddPendingTerms(L->gyros);
  int col = 0;
  for (GyroState& g : L->gyros) {
    const std::string tag = many_gyros ? "[" + g.id + "]" : "";
    const int begin = col;
    // Columns in the same order in both layouts: scale, gdrift, wh if fitted, each start's w0.
    auto add = [&](double* block, const std::vector<std::string>& names, bool eliminated) {
      if (!B.per_gyro) {
        B.variable_blocks.push_back(block);
        (eliminated ? B.eliminated_blocks : B.reduced_blocks).push_back(block);
      }
      for (const std::string& n : names) B.column_names.push_back(n);
      col += static_cast<int>(names.size());
    };
    if (B.per_gyro) {
      B.variable_blocks.push_back(g.block.data());
      B.eliminated_blocks.push_back(g.block.data());
    }
    add(g.scale.data(), BlockColumnNames(Block::kScale, kScaleSize, tag), false);
    add(g.gdrift.data(), BlockColumnNames(Block::kGDrift, kGDriftSize, tag), false);
    if (o.fit_wh)
      add(g.wh.data(), BlockColumnNames(Block::kAniso, 1, tag), false);
    else if (!B.per_gyro)
      P.SetParameterBlockConstant(g.wh.data());
    B.partition.sub_blocks.emplace_back();
    for (size_t s = 0; s < g.starts.size(); ++s) {
      B.partition.sub_blocks.back().push_back({col, col + 2});
      const std::string st =
          many_gyros ? "[" + g.id + ":" + g.starts[s] + "]" : "[" + g.starts[s] + "]";
      add(g.w0[s].data(), BlockColumnNames(Block::kStartDrift, kStartDriftSize, st), true);
    }
    B.partition.local_columns.push_back({begin, col});
  }
  B.partition.shared_begin = col;
  bool gamma_prior = false;
  std::vector<double*> angle_blocks;
  for (PositionState& p : L->positions) {
    if (!o.estimate_passport) {
      P.SetParameterBlockConstant(p.angles_rad.data());
      continue;
    }
    B.variable_blocks.push_back(p.angles_rad.data());
    B.reduced_blocks.push_back(p.angles_rad.data());
    angle_blocks.push_back(p.angles_rad.data());
    for (const std::string& n : BlockColumnNames(Block::kAngles, kAngleSize, "[" + p.label + "]"))
      B.column_names.push_back(n);
    col += kAngleSize;
    for (int k = 0; k < kAngleSize; ++k) {
      if (!p.prior_sigma_rad[k]) continue;
      B.residual_order.push_back(
          P.AddResidualBlock(new AnglePriorResidual(k, p.prior_rad[k], *p.prior_sigma_rad[k]),
                             nullptr, p.angles_rad.data()));
      ++B.priors;
      if (k == kGamma) gamma_prior = true;
    }
  }
  B.partition.shared_end = col;
  if (o.estimate_passport && !gamma_prior && !angle_blocks.empty()) {
    B.residual_order.push_back(P.AddResidualBlock(
        new MeanGammaGaugeResidual(static_cast<int>(angle_blocks.size()), o.gauge_sigma_rad),
        nullptr, angle_blocks));
    B.gauge = 1;
  }
  return B;
}

ceres::Solver::Summary Solve(BuiltProblem* B, const JointOptions& o) {
  ceres::Solver::Options so;
  so.max_num_iterations = o.max_iterations;
  so.num_threads = o.num_threads;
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
    const Mat3<double> At = OrientationError(ang[0], ang[1], ang[2]) * ri.set_position_R_c_g;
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

}  // namespace

CalibrationResult JointCalibration(const MeasurementSet& set, const StandPassport& passport,
                                   const Site& site, const JointOptions& o) {
  o.Validate();
  if (set.rows.empty()) ThrowBadInput("joint.empty", set.source + ": no measurement rows");
  ValidateMeasurementSet(set);
  Layout L = MakeLayout(set, passport);
  const std::vector<RateSpaceFit> start = FitRateSpace(set, passport, site, o.fit_wh);
  for (size_t i = 0; i < L.gyros.size(); ++i) InitialiseGyro(start[i], o.fit_wh, &L.gyros[i]);
  double j_size_mA = 0.0;
  for (const MeasurementRow& row : set.rows)
    j_size_mA = std::max(j_size_mA, row.J_mA.cwiseAbs().maxCoeff());

  // Solve. Without sigma columns the rows are weighted by one noise level s estimated from the
  // residuals, s^2 = sum |J^ - J|^2 / dof; with priors the weight moves the solution, so solve
  // again until s settles (without priors the first pass is final and only the scale changes).
  double noise_used_mA = 1.0, noise_mA = 0.0, sigma_factor = 1.0;
  BuiltProblem B;
  ceres::Solver::Summary summary;
  int iterations = 0, dof = 0;
  const int passes = L.has_sigmas ? 1 : o.noise_level_passes;
  for (int pass = 0; pass < passes; ++pass) {
    B = Build(set, &L, site, o, noise_used_mA);
    summary = Solve(&B, o);
    if (B.per_gyro)
      for (GyroState& g : L.gyros) g.Unpack(o.fit_wh);
    iterations += static_cast<int>(summary.iterations.size()) - 1;
    dof = B.data_residuals + B.priors + B.gauge - static_cast<int>(B.column_names.size());
    if (L.has_sigmas || dof <= 0) break;
    noise_mA = std::sqrt(ComputeRowResiduals(set, L, site).current_sq_mA2 / dof);
    const double next = std::max(noise_mA, 1e-12 * j_size_mA + 1e-300);
    if (B.priors == 0 || std::abs(next / noise_used_mA - 1.0) < 1e-3 || pass + 1 == passes) {
      sigma_factor = noise_mA / noise_used_mA;
      break;
    }
    noise_used_mA = next;
  }

  // The Jacobian at the solution, columns in the order of B.column_names.
  ceres::Problem::EvaluateOptions eo;
  eo.parameter_blocks = B.variable_blocks;
  eo.residual_blocks = B.residual_order;
  eo.num_threads = o.num_threads;
  double cost = 0.0;
  ceres::CRSMatrix jacobian;
  // Without a loss, one pass over the residual blocks gives the Jacobian and the cost. With one,
  // Ceres' Evaluate: the Jacobian with the loss's reweighting (what the fit saw), the cost
  // without it (chi2 is of the whitened residuals themselves).
  if (!EvaluateSparseJacobian(*B.problem, B.residual_order, B.variable_blocks, &cost, &jacobian)) {
    B.problem->Evaluate(eo, &cost, nullptr, nullptr, &jacobian);
    eo.apply_loss_function = false;
    B.problem->Evaluate(eo, &cost, nullptr, nullptr, nullptr);
    DropExactZeros(&jacobian);
  }
  ArrowAnalysisOptions ao;
  ao.null_threshold = o.null_threshold;
  ao.near_threshold = o.near_threshold;
  ao.num_threads = o.num_threads;
  std::vector<int> constraint_rows;
  if (B.gauge) constraint_rows.push_back(jacobian.num_rows - 1);
  const JacobianAnalysis an = AnalyzeArrowJacobian(jacobian, B.partition, ao, constraint_rows);

  CalibrationResult res;
  res.method = "joint";
  res.rank = an.rank;
  res.parameter_count = an.columns;
  bool any_null = false;
  for (const JacobianDirection& d : an.directions) {
    UnobservableDirection u;
    for (int c : d.columns) u.parameters.push_back(B.column_names[c]);
    u.weights = d.weights;
    u.relative_singular_value = d.relative_singular_value;
    res.unobservable.push_back(u);
    any_null = any_null || d.null;
  }
  if (any_null && !o.allow_unobservable) {
    std::string remedies;
    for (const Remedy& r : o.unobservable_remedies)
      remedies += ", or " + RequestField(r.field, r.value);
    ThrowUnanswerable(
        "joint.unobservable",
        fmt::format("{}: the data cannot determine every requested parameter (Jacobian rank {} "
                    "of {}); add positions, base azimuths or passport priors{}; the directions:{}",
                    set.source.empty() ? "joint fit" : set.source, an.rank, an.columns, remedies,
                    DescribeDirections(res.unobservable, o.null_threshold)),
        Reason::kUnobservable, {}, o.unobservable_remedies);
  }

  // A fit that ran out of iterations is not an answer (docs/formats.md: divergence is exit 3),
  // with or without --allow-unobservable (which admits unobservable directions in a converged
  // fit only). It happens where weak directions make the cost nearly flat; they are named.
  if (summary.termination_type != ceres::CONVERGENCE) {
    bool weak = false;
    for (const UnobservableDirection& d : res.unobservable)
      weak = weak || d.relative_singular_value < o.near_threshold;
    ThrowUnanswerable(
        "joint.no-convergence",
        fmt::format("{}: the joint fit did not converge ({} after {} iterations; Jacobian rank {} "
                    "of {}): {}",
                    set.source.empty() ? "joint fit" : set.source,
                    ceres::TerminationTypeToString(summary.termination_type), iterations, an.rank,
                    an.columns,
                    weak ? "the cost is nearly flat along weak directions; add priors (" +
                               RequestField("level_prior_arcsec") +
                               "), positions or base azimuths:" +
                               DescribeDirections(res.unobservable, o.near_threshold, "weak")
                         : std::string("every direction is determined, so look for gross errors "
                                       "in the rows (a robust loss on them, a wrong sign or "
                                       "label) or a starting point far from the answer")),
        Reason::kDiverged, {},
        weak ? std::vector<Remedy>{{"level_prior_arcsec", ""}} : std::vector<Remedy>{});
  }

  const bool sigmas_known = L.has_sigmas || dof > 0;
  auto estimate = [&](double value, int column, double unit_scale) {
    Estimate e;
    e.value = value * unit_scale;
    if (sigmas_known && an.sigma[column]) e.sigma = *an.sigma[column] * sigma_factor * unit_scale;
    return e;
  };
  int col = 0;
  for (const GyroState& g : L.gyros) {
    GyroCalibration gc;
    gc.id = g.id;
    // Columns follow the blocks' layouts, as BlockColumnNames named them.
    for (int k = 0; k < kScaleSize; ++k)
      gc.parameters[GyroParameterAt(Block::kScale, k).name] = estimate(g.scale[k], col++, 1.0);
    for (int k = 0; k < kGDriftSize; ++k)
      gc.parameters[GyroParameterAt(Block::kGDrift, k).name] = estimate(g.gdrift[k], col++, 1.0);
    const char* wh_name = GyroParameterAt(Block::kAniso, 0).name;
    if (o.fit_wh) {
      gc.parameters[wh_name] = estimate(g.wh[0], col++, 1.0);
    } else {
      Estimate wh;
      wh.fitted = false;
      gc.parameters[wh_name] = wh;
    }
    for (size_t s = 0; s < g.starts.size(); ++s) {
      std::array<Estimate, 2>& w0 = gc.drift_deg_h[g.starts[s]];
      w0[0] = estimate(g.w0[s][0], col++, 1.0);
      w0[1] = estimate(g.w0[s][1], col++, 1.0);
    }
    res.gyros.push_back(gc);
  }
  if (o.estimate_passport) {
    std::map<std::string, std::array<Estimate, 3>> angles;
    for (const PositionState& p : L.positions) {
      for (int k = 0; k < kAngleSize; ++k)
        angles[p.label][k] = estimate(p.angles_rad[k], col++, kRadToDeg);
      res.passport_labels.push_back(p.label);
    }
    res.passport_deg = angles;
    if (sigmas_known)
      res.passport_covariance_rad2 = an.shared_covariance * (sigma_factor * sigma_factor);
  }
  const RowResiduals rr = ComputeRowResiduals(set, L, site);
  res.residual_rms_deg_h = std::sqrt(rr.rate_sq_deg2_h2 / rr.components);
  res.dof = dof;
  if (L.has_sigmas) res.chi2 = 2.0 * cost;
  res.method_details["iterations"] = iterations;
  res.method_details["linear_solver"] =
      ceres::LinearSolverTypeToString(summary.linear_solver_type_used);
  res.method_details["termination"] = ceres::TerminationTypeToString(summary.termination_type);
  if (!L.has_sigmas) res.method_details["noise_level_mA"] = noise_mA;
  if (o.estimate_passport) res.method_details["gauge"] = B.gauge ? "mean gamma = 0" : "priors";
  if (B.gls_starts) res.method_details["walk_covariance_starts"] = B.gls_starts;
  if (o.loss != JointLoss::kNone)
    res.method_details["loss"] = o.loss == JointLoss::kHuber ? "huber" : "cauchy";
  return res;
}

}  // namespace dtg
