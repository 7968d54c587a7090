// The joint fit's columns, written once: where each fitted parameter sits in the Jacobian that
// the observability analysis reads (observability.h), so in its sigmas, its directions and the
// names the messages use. Per gyro, in this order: K [kScaleSize], Wn [kGDriftSize], wh if
// fitted, then every start's w0 [kStartDriftSize]; then, with the passport estimated, each
// position's (alpha, beta, gamma) [kAngleSize]. A gyro's columns are also the layout of its one
// parameter block (gyro_block_residual.h, GyroColumns::BlockLayout).
//
// Why one object: the estimator registers its Ceres parameter blocks in this order and reads
// the result back from it; when the two sides each counted columns themselves, the order was a
// contract between two loops that nothing checked.
#pragma once

#include <string>
#include <vector>

#include "dtg/estimators/joint/gyro_block_residual.h"
#include "dtg/estimators/observability/observability.h"
#include "dtg/label.h"

namespace dtg {

struct GyroColumns {
  int begin = 0, end = 0;  // [begin, end): the gyro's local group of the analysis
  int scale = 0;           // first of K's kScaleSize columns (= begin)
  int gdrift = 0;          // first of Wn's kGDriftSize columns
  int wh = -1;             // wh's column; -1: held (not fitted)
  std::vector<int> w0;     // first of each start's kStartDriftSize columns, in start order
  // The same columns as one parameter block, offsets relative to `begin`; a held wh is read
  // from `held_wh`.
  GyroBlockLayout BlockLayout(const double* held_wh) const;
};

struct ColumnLayout {
  std::vector<GyroColumns> gyros;
  std::vector<int> angles;  // first of each position's kAngleSize columns; empty: passport held
  int shared_begin = 0, shared_end = 0;  // [begin, end): the angles (the analysis' shared group)
  int size() const { return columns; }
  // A column's name: "Kx", "w0x[s1]", "alpha[1A]", ... Made when asked (a message, a direction)
  // from the gyros' ids and starts and the positions' labels, not kept for every column: a file
  // of 10^5 starts has 2 10^5 w0 columns.
  std::string Name(int column) const;
  // The analysis' partition: one local group per gyro, its starts' w0 as sub-blocks, the angles
  // shared.
  ArrowPartition Partition() const;

  int columns = 0;
  bool many_gyros = false;                      // names carry the gyro's id
  std::vector<std::string> gyro_ids;            // per gyro
  std::vector<std::vector<Label>> gyro_starts;  // per gyro, its starts in column order
  std::vector<std::string> position_labels;     // of the estimated angles, in column order
};

// One gyro as the layout needs it: its id and its starts, in the order of the fit's state.
struct GyroStarts {
  std::string id;
  std::vector<Label> starts;
};

// Names carry the block's position in brackets: "[s1]" and "[1A]"; with several gyros every
// gyro parameter is tagged by its gyro, "Kx[g7]", "w0x[g7:s1]".
ColumnLayout MakeColumnLayout(const std::vector<GyroStarts>& gyros,
                              const std::vector<std::string>& position_labels, bool fit_wh,
                              bool estimate_passport);

}  // namespace dtg
