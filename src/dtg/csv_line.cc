#include "dtg/csv_line.h"

#include "dtg/error.h"

namespace dtg {

std::vector<CsvField> SplitCsvLine(const std::string& line, const std::string& source,
                                   int line_no) {
  std::vector<CsvField> fields;
  size_t i = 0;
  while (true) {
    CsvField f;
    f.column = static_cast<int>(i) + 1;
    while (i < line.size() && (line[i] == ' ' || line[i] == '\t')) ++i;
    if (i < line.size() && line[i] == '"') {
      const int quote_col = static_cast<int>(i) + 1;
      ++i;
      bool closed = false;
      while (i < line.size()) {
        if (line[i] == '"') {
          if (i + 1 < line.size() && line[i + 1] == '"') {
            f.text += '"';
            i += 2;
            continue;
          }
          ++i;
          closed = true;
          break;
        }
        f.text += line[i++];
      }
      if (!closed)
        ThrowBadInput("csv.quote", Where(source, line_no, quote_col) + ": unterminated quote");
      while (i < line.size() && (line[i] == ' ' || line[i] == '\t' || line[i] == '\r')) ++i;
      if (i < line.size() && line[i] != ',')
        ThrowBadInput("csv.quote", Where(source, line_no, static_cast<int>(i) + 1) +
                                       ": text after a closing quote");
    } else {
      const size_t start = i;
      while (i < line.size() && line[i] != ',') ++i;
      f.text = line.substr(start, i - start);
      while (!f.text.empty() &&
             (f.text.back() == ' ' || f.text.back() == '\t' || f.text.back() == '\r'))
        f.text.pop_back();
    }
    fields.push_back(f);
    if (i >= line.size()) break;
    ++i;  // the comma
  }
  return fields;
}

std::map<std::string, std::size_t> CsvHeaderColumns(const std::vector<CsvField>& header,
                                                    const std::string& source, int line_no,
                                                    const std::string& id_prefix,
                                                    const std::vector<const char*>& required,
                                                    const std::string& required_note) {
  std::map<std::string, std::size_t> col;
  for (std::size_t k = 0; k < header.size(); ++k) {
    const CsvField& h = header[k];
    if (h.text.empty())
      ThrowBadInput(id_prefix + ".header",
                    Where(source, line_no, h.column) + ": empty column name");
    if (!col.emplace(h.text, k).second)
      ThrowBadInput(id_prefix + ".header", Where(source, line_no, h.column) + ": column '" +
                                               Excerpt(h.text) + "' appears twice");
  }
  for (const char* name : required)
    if (!col.count(name))
      ThrowBadInput(id_prefix + ".missing-column", Where(source, line_no, 1) +
                                                       ": required column '" + Excerpt(name) +
                                                       "' is missing " + required_note);
  return col;
}

bool IsBlankCsvLine(const std::string& line) {
  return line.find_first_not_of(" \t\r") == std::string::npos;
}

}  // namespace dtg
