#include "dtg/samples_csv.h"

#include <cmath>
#include <map>
#include <sstream>

#include "dtg/csv_line.h"
#include "dtg/error.h"
#include "dtg/file_kind.h"
#include "dtg/measurements.h"
#include "dtg/samples_csv_writer.h"
#include "dtg/text_number.h"

namespace dtg {

namespace {

const std::vector<const char*> kColumns = {"start", "position", "t_s", "Jx_mA", "Jy_mA"};

}  // namespace

std::string FormatSamplesCsv(const std::vector<SampleBlock>& blocks, const std::string& comment) {
  std::string text;
  SamplesCsvWriter out([&text](std::string_view piece) { text.append(piece); }, comment);
  for (const SampleBlock& b : blocks) out.Block(b);
  out.Finish();
  return text;
}

std::vector<SampleBlock> ReadSamplesCsv(const std::string& path,
                                        const std::function<void(double)>& progress) {
  return ParseSamplesCsv(ReadInputFile(path, kSamplesInput), path, progress);
}

std::vector<SampleBlock> ParseSamplesCsv(const std::string& text, const std::string& source,
                                         const std::function<void(double)>& progress) {
  RefuseOtherKind("samples.format", source, text, {kSamplesTag});
  std::vector<SampleBlock> blocks;
  std::map<std::pair<std::string, std::string>, std::size_t> index;
  std::map<std::string, std::size_t> col;
  std::size_t header_size = 0;
  std::istringstream in(text);
  std::string line;
  int line_no = 0;
  while (std::getline(in, line)) {
    ++line_no;
    if (progress && line_no % 65536 == 0)
      progress(static_cast<double>(in.tellg()) / static_cast<double>(text.size()));
    if (line_no == 1 && line.rfind("\xEF\xBB\xBF", 0) == 0) line.erase(0, 3);  // UTF-8 BOM
    if (IsBlankCsvLine(line) || line[line.find_first_not_of(" \t")] == '#') continue;
    const std::vector<CsvField> fields = SplitCsvLine(line, source, line_no);
    if (header_size == 0) {
      col = CsvHeaderColumns(fields, source, line_no, "samples", kColumns,
                             "(a raw-samples file has start, position, t_s, Jx_mA, Jy_mA)");
      header_size = fields.size();
      continue;
    }
    if (fields.size() != header_size)
      ThrowBadInput("samples.ragged", Where(source, line_no, fields.back().column) + ": " +
                                          std::to_string(fields.size()) +
                                          " fields, but the header has " +
                                          std::to_string(header_size));
    auto field = [&](const char* name) -> const CsvField& { return fields[col.at(name)]; };
    auto number = [&](const char* name) {
      const CsvField& f = field(name);
      if (f.text.empty())
        ThrowBadInput("samples.empty-field", Where(source, line_no, f.column) + ": empty " + name);
      const std::optional<double> v = ParseFiniteDouble(f.text);
      if (!v)
        ThrowBadInput("samples.number", Where(source, line_no, f.column) + ": " + name + " = '" +
                                            Excerpt(f.text) + "' is not a finite number");
      return *v;
    };
    for (const char* name : {"start", "position"})
      if (field(name).text.empty())
        ThrowBadInput("samples.empty-field",
                      Where(source, line_no, field(name).column) + ": empty " + name);
    const double t_s = number("t_s");
    const double jx = number("Jx_mA"), jy = number("Jy_mA");
    for (const char* name : {"Jx_mA", "Jy_mA"}) {
      const double v = name[1] == 'x' ? jx : jy;
      if (std::fabs(v) > kMaxTorquerCurrent_mA)
        ThrowBadInput("samples.range", Where(source, line_no, field(name).column) + ": " + name +
                                           " = " + field(name).text + " mA is beyond 1e4 mA");
    }
    const auto key = std::make_pair(field("start").text, field("position").text);
    auto [it, inserted] = index.emplace(key, blocks.size());
    if (inserted) {
      blocks.push_back({});
      blocks.back().start = key.first;
      blocks.back().position = key.second;
    }
    SampleBlock& b = blocks[it->second];
    if (!b.t_s.empty() && !(t_s > b.t_s.back()))
      ThrowBadInput("samples.time-order",
                    Where(source, line_no, field("t_s").column) + ": t_s = " + field("t_s").text +
                        " s does not follow line " + std::to_string(b.line.back()) +
                        " (t_s = " + FormatDouble(b.t_s.back()) + " s) of start '" +
                        Excerpt(b.start) + "', position '" + Excerpt(b.position) +
                        "': the samples of a visit must be in increasing time");
    b.t_s.push_back(t_s);
    b.Jx_mA.push_back(jx);
    b.Jy_mA.push_back(jy);
    b.line.push_back(line_no);
  }
  if (header_size == 0) ThrowBadInput("samples.empty", source + ": no header (an empty file?)");
  if (blocks.empty()) ThrowBadInput("samples.empty", source + ": no sample rows");
  return blocks;
}

}  // namespace dtg
