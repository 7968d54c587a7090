#include "dtg/estimators/joint/column_layout.h"

#include <algorithm>

#include "dtg/parameters.h"

namespace dtg {

namespace {

// The name of column `index` of a parameter block, from the parameter table.
const char* BlockColumnName(Block block, int index) {
  return block == Block::kStartDrift ? kStartDriftTable[index].name
         : block == Block::kAngles   ? kAngleTable[index].name
                                     : GyroParameterAt(block, index).name;
}

}  // namespace

GyroBlockLayout GyroColumns::BlockLayout(const double* held_wh) const {
  GyroBlockLayout l;
  l.size = end - begin;
  l.wh_offset = wh >= 0 ? wh - begin : -1;
  l.w0_begin = gdrift - begin + kGDriftSize + (wh >= 0 ? 1 : 0);
  l.held_wh = held_wh;
  return l;
}

ArrowPartition ColumnLayout::Partition() const {
  ArrowPartition p;
  for (const GyroColumns& g : gyros) {
    p.local_columns.push_back({g.begin, g.end});
    p.sub_blocks.emplace_back();
    for (int w : g.w0) p.sub_blocks.back().push_back({w, w + kStartDriftSize});
  }
  p.shared_begin = shared_begin;
  p.shared_end = shared_end;
  return p;
}

std::string ColumnLayout::Name(int column) const {
  if (column >= shared_begin) {
    const int p = (column - shared_begin) / kAngleSize;
    return std::string(BlockColumnName(Block::kAngles, (column - shared_begin) % kAngleSize)) +
           "[" + position_labels.at(p) + "]";
  }
  // The gyro whose columns hold it: the last that begins at or before it.
  const auto it = std::upper_bound(gyros.begin(), gyros.end(), column,
                                   [](int c, const GyroColumns& g) { return c < g.begin; });
  const std::size_t g = static_cast<std::size_t>(it - gyros.begin()) - 1;
  const GyroColumns& c = gyros.at(g);
  const std::string tag = many_gyros ? "[" + gyro_ids[g] + "]" : "";
  if (column < c.gdrift) return BlockColumnName(Block::kScale, column - c.scale) + tag;
  if (column < c.gdrift + kGDriftSize)
    return BlockColumnName(Block::kGDrift, column - c.gdrift) + tag;
  if (column == c.wh) return BlockColumnName(Block::kAniso, 0) + tag;
  const int s = (column - c.w0.front()) / kStartDriftSize;
  const Label& start = gyro_starts[g].at(s);
  return BlockColumnName(Block::kStartDrift, (column - c.w0.front()) % kStartDriftSize) +
         (many_gyros ? "[" + gyro_ids[g] + ":" + start + "]" : "[" + start + "]");
}

ColumnLayout MakeColumnLayout(const std::vector<GyroStarts>& gyros,
                              const std::vector<std::string>& position_labels, bool fit_wh,
                              bool estimate_passport) {
  ColumnLayout L;
  L.many_gyros = gyros.size() > 1;
  for (const GyroStarts& g : gyros) {
    GyroColumns c;
    c.begin = c.scale = L.columns;
    L.columns += kScaleSize;
    c.gdrift = L.columns;
    L.columns += kGDriftSize;
    if (fit_wh) c.wh = L.columns++;
    c.w0.reserve(g.starts.size());
    for (std::size_t s = 0; s < g.starts.size(); ++s) {
      c.w0.push_back(L.columns);
      L.columns += kStartDriftSize;
    }
    c.end = L.columns;
    L.gyros.push_back(std::move(c));
    L.gyro_ids.push_back(g.id);
    L.gyro_starts.push_back(g.starts);
  }
  L.shared_begin = L.columns;
  if (estimate_passport)
    for (const std::string& label : position_labels) {
      L.angles.push_back(L.columns);
      L.columns += kAngleSize;
      L.position_labels.push_back(label);
    }
  L.shared_end = L.columns;
  return L;
}

}  // namespace dtg
