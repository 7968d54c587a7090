// The parameter table: the one place where a parameter of the model has its identity (contract
// name, unit, block, index in the block, place and sign in the model's matrices, description).
// Every reader, writer, estimator, study, simulator and printer walks this table; nothing else
// lists parameter names or their order. Adding a parameter is one row here plus its physics.
//
// Blocks group parameters by physical meaning (as the estimators' parameter blocks do):
//   scale  [4]  K  = [[Kx, Kxy], [Kyx, Ky]]       deg/h/mA, row-major: Kx, Kxy, Kyx, Ky
//   gdrift [4]  Wn = [[wgx, -wkvx], [wkvy, wgy]]   deg/h/g, stored as wgx, wgy, wkvx, wkvy
//   aniso  [1]  wh                                 deg/h/g^2
//   w0     [2]  w0x, w0y per start                 deg/h
//   angles [3]  alpha, beta, gamma per position    rad inside, deg in files
// The table's order is the contract's output order (Kx, Ky, Kxy, Kyx, wgx, wgy, wkvx, wkvy, wh);
// the blocks' inner order is the index column.
#pragma once

#include <array>
#include <cstddef>
#include <string_view>

namespace dtg {

enum class Block { kScale, kGDrift, kAniso, kStartDrift, kAngles };

// Layouts of the blocks (the `index` column below).
enum ScaleIndex { kKx = 0, kKxy = 1, kKyx = 2, kKy = 3, kScaleSize = 4 };
enum GDriftIndex { kWgx = 0, kWgy = 1, kWkvx = 2, kWkvy = 3, kGDriftSize = 4 };
enum StartDriftIndex { kW0x = 0, kW0y = 1, kStartDriftSize = 2 };
enum AngleIndex { kAlpha = 0, kBeta = 1, kGamma = 2, kAngleSize = 3 };

struct ParameterInfo {
  const char* name;  // contract name: JSON keys, CSV/YAML keys, table rows
  const char* unit;  // unit in files and tables
  Block block;
  int index;  // position inside its block
  // The element of K (scale) or Wn (gdrift) the parameter is, and its sign there: the model
  // matrix element (row, col) = sign * value. Unused (0, 0, +1) for the other blocks.
  int row = 0, col = 0;
  double sign = 1.0;
  // Part of the seed's model (eq. 2 without wh): what the analytic and iterative methods solve
  // and what studies score.
  bool seed = true;
  const char* description = "";
  // The term IEEE Std 813-1988 (specification format guide and test procedure for two-degree-
  // of-freedom dynamically tuned gyros) gives it, in the inertial-sensor terminology of IEEE Std
  // 528: a rate-rebalance loop measures rate through the torquer current, so K is the torquer
  // scale factor matrix and its off-diagonal terms the torquer axis misalignment; the drifts are
  // drift rates, g-insensitive (bias), g-sensitive (mass unbalance, and the DTG's quadrature
  // term) and g^2-sensitive (anisoelastic). The standard's symbols and signs differ from ours:
  // this maps meaning (docs/report.md keeps the same table). "": the standard has none.
  const char* ieee813 = "";
};

// Gyro parameters that do not change between starts, in contract order.
inline constexpr std::array<ParameterInfo, 9> kGyroParameterTable = {{
    {"Kx", "deg/h/mA", Block::kScale, kKx, 0, 0, 1.0, true, "scale factor, x axis",
     "torquer scale factor, X"},
    {"Ky", "deg/h/mA", Block::kScale, kKy, 1, 1, 1.0, true, "scale factor, y axis",
     "torquer scale factor, Y"},
    {"Kxy", "deg/h/mA", Block::kScale, kKxy, 0, 1, 1.0, true, "cross-coupling of Jy into x",
     "torquer axis misalignment (cross-coupling), Y torquer into X rate"},
    {"Kyx", "deg/h/mA", Block::kScale, kKyx, 1, 0, 1.0, true, "cross-coupling of Jx into y",
     "torquer axis misalignment (cross-coupling), X torquer into Y rate"},
    {"wgx", "deg/h/g", Block::kGDrift, kWgx, 0, 0, 1.0, true,
     "mass-unbalance drift, x, per g along x", "g-sensitive drift rate (mass unbalance), X"},
    {"wgy", "deg/h/g", Block::kGDrift, kWgy, 1, 1, 1.0, true,
     "mass-unbalance drift, y, per g along y", "g-sensitive drift rate (mass unbalance), Y"},
    // The quadrature drift of x enters with a minus sign: w_x gets -wkvx * ny (seed eq. 2).
    {"wkvx", "deg/h/g", Block::kGDrift, kWkvx, 0, 1, -1.0, true,
     "quadrature drift, x, per g along y", "g-sensitive drift rate, quadrature, X"},
    {"wkvy", "deg/h/g", Block::kGDrift, kWkvy, 1, 0, 1.0, true,
     "quadrature drift, y, per g along x", "g-sensitive drift rate, quadrature, Y"},
    {"wh", "deg/h/g^2", Block::kAniso, 0, 0, 0, 1.0, false, "anisoelastic drift, per g^2 (nz n)",
     "g^2-sensitive (anisoelastic) drift rate"},
}};
// Per-start turn-on drift, block w0.
inline constexpr std::array<ParameterInfo, 2> kStartDriftTable = {{
    {"w0x", "deg/h", Block::kStartDrift, kW0x, 0, 0, 1.0, true, "turn-on drift, x",
     "g-insensitive drift rate (bias) of this turn-on, X"},
    {"w0y", "deg/h", Block::kStartDrift, kW0y, 1, 0, 1.0, true, "turn-on drift, y",
     "g-insensitive drift rate (bias) of this turn-on, Y"},
}};
// Per-position orientation error of the stand, block angles (E = R1(alpha) R2(beta) R3(gamma)).
inline constexpr std::array<ParameterInfo, 3> kAngleTable = {{
    {"alpha", "deg", Block::kAngles, kAlpha, 0, 0, 1.0, true, "orientation error about x"},
    {"beta", "deg", Block::kAngles, kBeta, 0, 0, 1.0, true, "orientation error about y"},
    {"gamma", "deg", Block::kAngles, kGamma, 0, 0, 1.0, true, "orientation error about z"},
}};

inline constexpr std::size_t kGyroParameterCount = kGyroParameterTable.size();
// The seed's parameters come first in the table (tested), so their table positions are 0..N-1.
inline constexpr std::size_t kSeedParameterCount = [] {
  std::size_t n = 0;
  for (const ParameterInfo& p : kGyroParameterTable) n += p.seed ? 1 : 0;
  return n;
}();

// The table entry of a gyro parameter by contract name; nullptr when there is none.
constexpr const ParameterInfo* FindGyroParameter(std::string_view name) {
  for (const ParameterInfo& p : kGyroParameterTable)
    if (name == p.name) return &p;
  return nullptr;
}
// The IEEE Std 813 term of a gyro or start-drift parameter by contract name; "" when none.
constexpr std::string_view Ieee813Name(std::string_view name) {
  for (const ParameterInfo& p : kGyroParameterTable)
    if (name == p.name) return p.ieee813;
  for (const ParameterInfo& p : kStartDriftTable)
    if (name == p.name) return p.ieee813;
  return "";
}
// Position of an entry in kGyroParameterTable.
constexpr std::size_t TablePosition(const ParameterInfo& p) {
  return static_cast<std::size_t>(&p - kGyroParameterTable.data());
}
// The entry of block `b`, index `i` (e.g. the name of gdrift[2]).
constexpr const ParameterInfo& GyroParameterAt(Block b, int i) {
  for (const ParameterInfo& p : kGyroParameterTable)
    if (p.block == b && p.index == i) return p;
  return kGyroParameterTable[0];  // unreachable for valid (b, i): tested
}

}  // namespace dtg
