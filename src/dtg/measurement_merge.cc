#include "dtg/measurement_merge.h"

#include <filesystem>
#include <set>
#include <unordered_map>

#include "dtg/error.h"

namespace dtg {

std::string SourceStem(const std::string& path) {
  return std::filesystem::path(path).stem().string();
}

MeasurementSet MergeMeasurementSets(const std::vector<NamedSet>& sets) {
  if (sets.size() == 1) return sets.front().set;
  return MergeMeasurementSets(std::vector<NamedSet>(sets));
}

MeasurementSet MergeMeasurementSets(std::vector<NamedSet>&& sets) {
  if (sets.size() == 1) return std::move(sets.front().set);
  MeasurementSet out;
  std::set<std::string> names;
  std::size_t rows = 0;
  for (const NamedSet& s : sets) rows += s.set.rows.size();
  out.rows.reserve(rows);
  // Each set was validated alone; across sets a label must still be one stand position, and the
  // sigma columns all present or all absent. Checked here, where each row's own file is known
  // (the merged set's line numbers belong to different files).
  LabelAngleCheck labels;
  const bool sigmas = !sets.empty() && !sets.front().set.rows.empty() &&
                      sets.front().set.rows.front().sigma_J_mA.has_value();
  const std::string first_source = sets.empty() ? std::string() : sets.front().set.source;
  for (NamedSet& s : sets) {
    if (!names.insert(s.name).second)
      ThrowBadInput("request.duplicate-source",
                    "two inputs are both called '" + s.name +
                        "': rename one (each names its starts and, without a gyro column, its "
                        "gyro in the joint fit)");
    if (s.set.rows.empty()) ThrowBadInput("csv.empty", s.set.source + ": no measurement rows");
    if (s.set.rows.front().sigma_J_mA.has_value() != sigmas)
      ThrowBadInput("csv.sigma", s.set.source + " and " + first_source +
                                     ": one gives sigma_Jx_mA/sigma_Jy_mA, the other does not");
    bool default_gyro = true;
    for (const MeasurementRow& r : s.set.rows) default_gyro = default_gyro && r.gyro == "gyro";
    // The rows of a start share its new name, as they shared the old one.
    const Label gyro(s.name);
    std::unordered_map<Label, Label> renamed;
    for (MeasurementRow& r : s.set.rows) {
      labels.Add(r, s.set.source);
      const auto [it, fresh] = renamed.try_emplace(r.start);
      if (fresh) it->second = Label(s.name + "/" + r.start);
      r.start = it->second;
      if (default_gyro) r.gyro = gyro;
      out.rows.push_back(std::move(r));
    }
    // The source's rows are in `out` now: its buffer goes before the next set's rows are moved.
    std::vector<MeasurementRow>().swap(s.set.rows);
    out.source += (out.source.empty() ? "" : ", ") + s.set.source;
  }
  return out;
}

}  // namespace dtg
