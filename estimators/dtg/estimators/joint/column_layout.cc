#include "dtg/estimators/joint/column_layout.h"

#include "dtg/parameters.h"

namespace dtg {

namespace {

// The column names of a parameter block in its layout order, from the parameter table, with a
// suffix such as "[s1]" or "[1A]".
void AppendBlockNames(Block block, int size, const std::string& suffix,
                      std::vector<std::string>* names) {
  for (int i = 0; i < size; ++i) {
    const char* name = block == Block::kStartDrift ? kStartDriftTable[i].name
                       : block == Block::kAngles   ? kAngleTable[i].name
                                                   : GyroParameterAt(block, i).name;
    names->push_back(name + suffix);
  }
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

ColumnLayout MakeColumnLayout(const std::vector<GyroStarts>& gyros,
                              const std::vector<std::string>& position_labels, bool fit_wh,
                              bool estimate_passport) {
  ColumnLayout L;
  const bool many_gyros = gyros.size() > 1;
  for (const GyroStarts& g : gyros) {
    const std::string tag = many_gyros ? "[" + g.id + "]" : "";
    GyroColumns c;
    c.begin = c.scale = L.size();
    AppendBlockNames(Block::kScale, kScaleSize, tag, &L.names);
    c.gdrift = L.size();
    AppendBlockNames(Block::kGDrift, kGDriftSize, tag, &L.names);
    if (fit_wh) {
      c.wh = L.size();
      AppendBlockNames(Block::kAniso, 1, tag, &L.names);
    }
    for (const std::string& s : g.starts) {
      c.w0.push_back(L.size());
      AppendBlockNames(Block::kStartDrift, kStartDriftSize,
                       many_gyros ? "[" + g.id + ":" + s + "]" : "[" + s + "]", &L.names);
    }
    c.end = L.size();
    L.gyros.push_back(std::move(c));
  }
  L.shared_begin = L.size();
  if (estimate_passport)
    for (const std::string& label : position_labels) {
      L.angles.push_back(L.size());
      AppendBlockNames(Block::kAngles, kAngleSize, "[" + label + "]", &L.names);
    }
  L.shared_end = L.size();
  return L;
}

}  // namespace dtg
