#include "dtg/measurements.h"

#include <algorithm>

#include <cctype>
#include <cmath>
#include <map>
#include <optional>
#include <sstream>
#include <utility>
#include <vector>

#include "dtg/atomic_file.h"
#include "dtg/csv_line.h"
#include "dtg/error.h"
#include "dtg/file_kind.h"
#include "dtg/input_file.h"
#include "dtg/text_number.h"

namespace dtg {

namespace {

constexpr double kMaxAngle_deg = 360.0;
// Physical limits (docs/formats.md, measurements CSV); the currents' is kMaxTorquerCurrent_mA.
// Below 1 pA or above 1 A a sigma is a unit error, and 1e308 squares to inf.
constexpr double kMinSigma_mA = 1e-9, kMaxSigma_mA = 1e3;
constexpr double kMaxLock_arcsec = 3600.0;  // as --lock-repeatability-arcsec
constexpr double kMaxTime_s = 1e10;         // ~300 years
constexpr long kMaxSamples = 1'000'000'000'000L;

bool IsDigits(const std::string& t, bool sign) {
  std::size_t i = sign && !t.empty() && (t[0] == '-' || t[0] == '+') ? 1 : 0;
  if (i >= t.size()) return false;
  for (; i < t.size(); ++i)
    if (!std::isdigit(static_cast<unsigned char>(t[i]))) return false;
  return true;
}

// "1,5": a decimal comma, the digits after it starting the next field.
bool LooksLikeDecimalComma(const std::string& whole, const std::string& fraction) {
  const std::size_t e = fraction.find_first_of("eE");
  return IsDigits(whole, true) && IsDigits(fraction.substr(0, e), false);
}

using Field = CsvField;

const std::vector<const char*> kRequired = {"start",   "position", "theta_deg",
                                            "phi_deg", "Jx_mA",    "Jy_mA"};

// ParseMeasurementsCsv's phases: the whole text's bytes, the header, each row's shape, then its
// fields (RowReader: one field by name, with file:line:column in every message).

void RejectControlBytes(const std::string& text, const std::string& source) {
  for (std::size_t i = 0; i < text.size(); ++i) {
    const unsigned char c = static_cast<unsigned char>(text[i]);
    if (c == 0 || (c < 0x20 && c != '\n' && c != '\r' && c != '\t') || c == 0x7f)
      ThrowBadInput("csv.binary", WhereInText(source, text, i) +
                                      ": control byte in the file: not a text CSV file");
  }
}

// The header row: its fields, the column of each name and its line (for the ragged-row message).
struct CsvHeader {
  std::vector<Field> fields;
  std::map<std::string, std::size_t> col;
  int line = 0;
};

CsvHeader ReadHeader(const std::string& line, std::vector<Field> fields, const std::string& source,
                     int line_no) {
  for (const char* d : {";", "\t"})
    if (fields.size() == 1 && line.find(d[0]) != std::string::npos)
      ThrowBadInput("csv.delimiter",
                    Where(source, line_no, static_cast<int>(line.find(d[0])) + 1) +
                        ": the header is separated by " +
                        (d[0] == ';' ? std::string("';'") : std::string("tabs")) +
                        "; dtg-measurements/1 separates fields by ',' and writes decimals "
                        "with a point");
  CsvHeader header;
  header.col = CsvHeaderColumns(fields, source, line_no, "csv", kRequired,
                                "(required: start, position, theta_deg, phi_deg, Jx_mA, Jy_mA)");
  if (header.col.count("sigma_Jx_mA") != header.col.count("sigma_Jy_mA"))
    ThrowBadInput("csv.missing-column", Where(source, line_no, 1) +
                                            ": give both sigma_Jx_mA and sigma_Jy_mA, or neither");
  header.fields = std::move(fields);
  header.line = line_no;
  return header;
}

// A row has as many fields as the header. Extra fields made of digits: a decimal comma split a
// number. The rightmost pair is reported, since angles (left) are mostly whole and currents
// (right) never are.
void CheckRowShape(const std::vector<Field>& fields, const CsvHeader& header,
                   const std::string& source, int line_no) {
  const std::size_t n = header.fields.size();
  if (fields.size() > n)
    for (std::size_t k = fields.size() - 1; k-- > 0;)
      if (LooksLikeDecimalComma(fields[k].text, fields[k + 1].text))
        ThrowBadInput("csv.decimal-comma", Where(source, line_no, fields[k].column) + ": '" +
                                               Excerpt(fields[k].text + "," + fields[k + 1].text) +
                                               "' looks like a decimal comma (the row has " +
                                               std::to_string(fields.size()) +
                                               " fields, the header " + std::to_string(n) +
                                               "); write decimals with a point: " + fields[k].text +
                                               "." + fields[k + 1].text);
  if (fields.size() != n)
    ThrowBadInput("csv.ragged", Where(source, line_no, fields.back().column) + ": " +
                                    std::to_string(fields.size()) +
                                    " fields, but the header (line " + std::to_string(header.line) +
                                    ") has " + std::to_string(n));
}

// The fields of one row of the right shape, read by column name.
class RowReader {
 public:
  RowReader(const std::vector<Field>& fields, const CsvHeader& header, const std::string& source,
            int line_no)
      : fields_(fields), header_(header), source_(source), line_no_(line_no) {}

  bool Has(const char* name) const { return header_.col.count(name) > 0; }
  const Field& At(const char* name) const { return fields_[header_.col.at(name)]; }
  std::string WhereIs(const char* name) const { return Where(source_, line_no_, At(name).column); }

  const std::string& Text(const char* name) const {
    const Field& f = At(name);
    if (f.text.empty()) ThrowBadInput("csv.empty-field", WhereIs(name) + ": empty " + name);
    return f.text;
  }

  double Number(const char* name) const {
    const Field& f = At(name);
    const std::optional<double> v = ParseFiniteDouble(f.text);
    if (!v) {
      const std::size_t comma = f.text.find(',');
      const bool decimal_comma =
          comma != std::string::npos &&
          LooksLikeDecimalComma(f.text.substr(0, comma), f.text.substr(comma + 1));
      ThrowBadInput(decimal_comma ? "csv.decimal-comma" : "csv.number",
                    WhereIs(name) + ": " + name + " = '" + Excerpt(f.text) +
                        (decimal_comma ? "' has a decimal comma; write decimals with a point"
                                       : "' is not a finite number"));
    }
    return *v;
  }

  double Bounded(const char* name, double lo, double hi, const char* unit) const {
    const double v = Number(name);
    if (!(v >= lo && v <= hi))
      ThrowBadInput("csv.range", WhereIs(name) + ": " + name + " = " + Excerpt(At(name).text) +
                                     " is outside [" + FormatDouble(lo) + ", " + FormatDouble(hi) +
                                     "] " + unit);
    return v;
  }

  double Angle(const char* name) const {
    const double v = Number(name);
    if (std::fabs(v) > kMaxAngle_deg)
      ThrowBadInput("csv.range", WhereIs(name) + ": " + name + " = " + Excerpt(At(name).text) +
                                     " is outside [-360, 360] deg");
    return v;
  }

  long Samples() const {
    const Field& f = At("samples");
    const std::optional<long> n = ParseLong(f.text);
    if (!n || *n < 1 || *n > kMaxSamples)
      ThrowBadInput("csv.number", WhereIs("samples") + ": samples = '" + Excerpt(f.text) +
                                      "' is not a positive whole number");
    return *n;
  }

 private:
  const std::vector<Field>& fields_;
  const CsvHeader& header_;
  const std::string& source_;
  int line_no_;
};

// sigma_Jx_mA, sigma_Jy_mA of a row whose lock repeatability (if any) is already read.
Eigen::Vector2d ReadSigmas(const RowReader& row, const MeasurementRow& r) {
  const Eigen::Vector2d s(row.Number("sigma_Jx_mA"), row.Number("sigma_Jy_mA"));
  // A row whose samples did not scatter (sigma 0) still has the lock term to come.
  const bool lock = r.lock_repeatability_arcsec && *r.lock_repeatability_arcsec > 0.0;
  for (int k = 0; k < 2; ++k) {
    const std::string at = row.WhereIs(k ? "sigma_Jy_mA" : "sigma_Jx_mA");
    if (!(s(k) > 0.0) && !(lock && s(k) == 0.0))
      ThrowBadInput("csv.range", at + (lock ? ": sigma must not be negative (mA)"
                                            : ": sigma must be positive (mA)"));
    // On a lock row the lock term comes on top, so a sigma of (nearly) 0 is what an export of
    // noise-free samples writes; elsewhere 1 pA is the smallest a weight may come from.
    if (!(s(k) <= kMaxSigma_mA) || (!lock && s(k) < kMinSigma_mA))
      ThrowBadInput("csv.range", at + ": sigma = " + FormatDouble(s(k)) + " mA is outside [" +
                                     (lock ? "0" : "1e-9") + ", 1000] mA (a unit error?)");
  }
  return s;
}

// sigma_dof of a row whose sigmas (if any) are already read.
double ReadSigmaDof(const RowReader& row, const MeasurementRow& r) {
  if (!r.sigma_J_mA)
    ThrowBadInput("csv.missing-column",
                  row.WhereIs("sigma_dof") + ": sigma_dof needs the sigma_J columns");
  const double nu = row.Number("sigma_dof");
  if (!(nu >= 1.0))
    ThrowBadInput("csv.range",
                  row.WhereIs("sigma_dof") + ": sigma_dof must be at least 1 (degrees of freedom)");
  return nu;
}

// One row, field by field in the order the checks report them; its names from `names`, so that
// the rows of one start (position, gyro) share one text.
MeasurementRow ReadRow(const RowReader& row, int line_no, LabelPool* names) {
  MeasurementRow r;
  r.line = line_no;
  r.start = (*names)(row.Text("start"));
  r.position = (*names)(row.Text("position"));
  if (row.Has("gyro")) r.gyro = (*names)(row.Text("gyro"));
  r.theta_deg = row.Angle("theta_deg");
  r.phi_deg = row.Angle("phi_deg");
  if (row.Has("base_azimuth_deg")) r.base_azimuth_deg = row.Angle("base_azimuth_deg");
  r.J_mA = {row.Bounded("Jx_mA", -kMaxTorquerCurrent_mA, kMaxTorquerCurrent_mA, "mA"),
            row.Bounded("Jy_mA", -kMaxTorquerCurrent_mA, kMaxTorquerCurrent_mA, "mA")};
  if (row.Has("lock_repeatability_arcsec"))
    r.lock_repeatability_arcsec =
        row.Bounded("lock_repeatability_arcsec", 0.0, kMaxLock_arcsec, "arcsec");
  if (row.Has("sigma_Jx_mA")) r.sigma_J_mA = ReadSigmas(row, r);
  if (row.Has("sigma_dof")) r.sigma_dof = ReadSigmaDof(row, r);
  if (row.Has("samples")) r.samples = row.Samples();
  if (row.Has("duration_s")) r.duration_s = row.Bounded("duration_s", 0.0, kMaxTime_s, "s");
  if (row.Has("t_start_s")) r.t_start_s = row.Bounded("t_start_s", -kMaxTime_s, kMaxTime_s, "s");
  return r;
}

// Lines that are neither blank nor comments: the header and the rows at most.
std::size_t ContentLines(const std::string& text) {
  std::size_t lines = 0;
  for (std::size_t pos = 0; pos < text.size();) {
    const std::size_t end = std::min(text.find('\n', pos), text.size());
    const std::size_t first = text.find_first_not_of(" \t\r", pos);
    if (first < end && text[first] != '#') ++lines;
    pos = end + 1;
  }
  return lines;
}

}  // namespace

const Label& MeasurementRow::DefaultGyro() {
  static const Label gyro("gyro");
  return gyro;
}

void ValidateMeasurementSet(const MeasurementSet& set) {
  if (set.rows.empty()) ThrowBadInput("csv.empty", set.source + ": no measurement rows");
  LabelAngleCheck labels;
  const bool sigmas = set.rows.front().sigma_J_mA.has_value();
  for (const MeasurementRow& r : set.rows) {
    if (r.sigma_J_mA.has_value() != sigmas)
      ThrowBadInput("csv.sigma", Where(set.source, r.line, 0) +
                                     ": sigma_Jx_mA/sigma_Jy_mA given on some rows only");
    labels.Add(r, set.source);
  }
}

void LabelAngleCheck::Add(const MeasurementRow& r, const std::string& source) {
  const auto [it, inserted] =
      seen_.try_emplace(r.position, Seen{r.theta_deg, r.phi_deg, r.line, &source});
  const Seen& s = it->second;
  if (inserted || (s.theta_deg == r.theta_deg && s.phi_deg == r.phi_deg)) return;
  const std::string other =
      s.source == &source ? "line " + std::to_string(s.line) : Where(*s.source, s.line, 0);
  ThrowBadInput("csv.label-angles",
                Where(source, r.line, 0) + ": position '" + Excerpt(r.position.view()) +
                    "' has theta_deg=" + FormatDouble(r.theta_deg) +
                    ", phi_deg=" + FormatDouble(r.phi_deg) + " but " + other +
                    " gave it theta_deg=" + FormatDouble(s.theta_deg) +
                    ", phi_deg=" + FormatDouble(s.phi_deg) + " (one label is one stand position)");
}

MeasurementSet ParseMeasurementsCsv(const std::string& text, const std::string& source) {
  MeasurementSet set;
  set.source = source;
  if (text.empty()) ThrowBadInput("csv.empty", source + ": empty file");
  RefuseOtherKind("csv.format", source, text, {kMeasurementsTag});
  RejectControlBytes(text, source);
  // The rows at once: a vector grown by doubling holds up to twice the rows, and its last
  // reallocation both copies.
  set.rows.reserve(ContentLines(text));
  std::string line;
  int line_no = 0;
  std::optional<CsvHeader> header;
  LabelPool names;
  // Line by line over the text itself (as std::getline splits it), not over a stream's copy.
  for (std::size_t pos = 0; pos < text.size();) {
    const std::size_t end = std::min(text.find('\n', pos), text.size());
    line.assign(text, pos, end - pos);
    pos = end + 1;
    ++line_no;
    if (line_no == 1 && line.rfind("\xEF\xBB\xBF", 0) == 0) line.erase(0, 3);  // UTF-8 BOM
    if (IsBlankCsvLine(line) || line[line.find_first_not_of(" \t")] == '#') continue;
    std::vector<Field> fields = SplitCsvLine(line, source, line_no);
    if (!header) {
      header = ReadHeader(line, std::move(fields), source, line_no);
      continue;
    }
    CheckRowShape(fields, *header, source, line_no);
    set.rows.push_back(ReadRow(RowReader(fields, *header, source, line_no), line_no, &names));
  }
  if (!header) ThrowBadInput("csv.empty", source + ": no header row (only comments?)");
  if (set.rows.empty()) ThrowBadInput("csv.empty", source + ": header but no measurement rows");
  ValidateMeasurementSet(set);
  return set;
}

MeasurementSet ReadMeasurementsCsv(const std::string& path) {
  return ParseMeasurementsCsv(ReadInputFile(path, kMeasurementsInput), path);
}

std::string FormatMeasurementsCsv(const MeasurementSet& set, const std::string& comment) {
  bool sigmas = !set.rows.empty(), samples = !set.rows.empty(), duration = !set.rows.empty();
  bool lock = !set.rows.empty(), t_start = !set.rows.empty(), dof = !set.rows.empty();
  for (const MeasurementRow& r : set.rows) {
    sigmas = sigmas && r.sigma_J_mA.has_value();
    samples = samples && r.samples.has_value();
    duration = duration && r.duration_s.has_value();
    lock = lock && r.lock_repeatability_arcsec.has_value();
    t_start = t_start && r.t_start_s.has_value();
    dof = dof && r.sigma_dof.has_value();
  }
  dof = dof && sigmas;
  std::ostringstream out;
  out << "# dtg-measurements/1\n";
  if (!comment.empty()) {
    std::istringstream c(comment);
    std::string l;
    while (std::getline(c, l)) out << "# " << l << "\n";
  }
  out << "gyro,start,position,theta_deg,phi_deg,base_azimuth_deg,Jx_mA,Jy_mA";
  if (sigmas) out << ",sigma_Jx_mA,sigma_Jy_mA";
  if (dof) out << ",sigma_dof";
  if (samples) out << ",samples";
  if (duration) out << ",duration_s";
  if (lock) out << ",lock_repeatability_arcsec";
  if (t_start) out << ",t_start_s";
  out << "\n";
  auto quoted = [](const std::string& s) {
    if (s.find_first_of(",\"#") == std::string::npos) return s;
    std::string q = "\"";
    for (char c : s) q += (c == '"') ? std::string("\"\"") : std::string(1, c);
    return q + "\"";
  };
  for (const MeasurementRow& r : set.rows) {
    out << quoted(r.gyro) << ',' << quoted(r.start) << ',' << quoted(r.position) << ','
        << FormatDouble(r.theta_deg) << ',' << FormatDouble(r.phi_deg) << ','
        << FormatDouble(r.base_azimuth_deg) << ',' << FormatDouble(r.J_mA(0)) << ','
        << FormatDouble(r.J_mA(1));
    if (sigmas)
      out << ',' << FormatDouble((*r.sigma_J_mA)(0)) << ',' << FormatDouble((*r.sigma_J_mA)(1));
    if (dof) out << ',' << FormatDouble(*r.sigma_dof);
    if (samples) out << ',' << *r.samples;
    if (duration) out << ',' << FormatDouble(*r.duration_s);
    if (lock) out << ',' << FormatDouble(*r.lock_repeatability_arcsec);
    if (t_start) out << ',' << FormatDouble(*r.t_start_s);
    out << "\n";
  }
  return out.str();
}

void WriteMeasurementsCsv(const std::string& path, const MeasurementSet& set,
                          const std::string& comment) {
  WriteFileAtomically(path, FormatMeasurementsCsv(set, comment));
}

std::vector<std::string> PositionLabels(const MeasurementSet& set) {
  std::vector<std::string> labels;
  for (const MeasurementRow& r : set.rows)
    if (std::find(labels.begin(), labels.end(), r.position) == labels.end())
      labels.push_back(r.position);
  return labels;
}

std::vector<StandStop> StandStopsOf(const MeasurementSet& set) {
  std::vector<StandStop> stops;
  for (const MeasurementRow& r : set.rows)
    if (std::none_of(stops.begin(), stops.end(),
                     [&](const StandStop& s) { return s.label == r.position; }))
      stops.push_back({r.position, r.theta_deg, r.phi_deg});
  return stops;
}

}  // namespace dtg
