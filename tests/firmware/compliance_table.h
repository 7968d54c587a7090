// The protocol-compliance table of docs/firmware.md, read as the tests check it (the core on the
// host's board: fw_compliance_test.cc; the ELF on the simulated chip: hil_compliance_test.cc),
// and the command table of docs/protocol.md it must cover.
//
//   | command | firmware | the test sends | reply |
//   the third column: `LINE` [then `LINE`]... sent in turn to a fresh device; the fourth: `TEXT`,
//   the last reply, where <...> is any field (no comma) and `#<block>` a sample block.
#pragma once

#include <fstream>
#include <regex>
#include <sstream>
#include <string>
#include <vector>

namespace dtg::firmware::test {

struct ComplianceRow {
  std::string command;             // as protocol.md's table names it
  std::vector<std::string> sends;  // the lines, in order
  std::string reply;               // the last one's pattern
};

inline std::string ReadText(const std::string& path) {
  std::ifstream in(path);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

// Cells of a markdown table row, split at '|' but not at "\|" (kept as "|").
inline std::vector<std::string> Cells(const std::string& row) {
  std::vector<std::string> cells;
  std::string cell;
  for (std::size_t i = 1; i < row.size(); ++i) {
    if (row[i] == '\\' && i + 1 < row.size() && row[i + 1] == '|') {
      cell += '|';
      ++i;
    } else if (row[i] == '|') {
      cells.push_back(cell);
      cell.clear();
    } else {
      cell += row[i];
    }
  }
  for (std::string& c : cells) {
    c.erase(0, c.find_first_not_of(' '));
    c.erase(c.find_last_not_of(' ') + 1);
  }
  return cells;
}

// The `...` spans of a cell, in order.
inline std::vector<std::string> Quoted(const std::string& cell) {
  std::vector<std::string> out;
  for (std::size_t a = cell.find('`'); a != std::string::npos; a = cell.find('`', a + 1)) {
    const std::size_t b = cell.find('`', a + 1);
    if (b == std::string::npos) break;
    out.push_back(cell.substr(a + 1, b - a - 1));
    a = b;
  }
  return out;
}

// The table's rows below the heading `section` ("## Protocol compliance").
inline std::vector<std::vector<std::string>> TableUnder(const std::string& text,
                                                        const std::string& section) {
  std::vector<std::vector<std::string>> rows;
  std::istringstream in(
      text.substr(text.find(section) == std::string::npos ? text.size() : text.find(section)));
  std::string line;
  bool in_table = false;
  while (std::getline(in, line)) {
    if (line.rfind("|", 0) != 0) {
      if (in_table) break;
      continue;
    }
    in_table = true;
    if (line.rfind("|---", 0) == 0) continue;
    rows.push_back(Cells(line));
  }
  if (!rows.empty()) rows.erase(rows.begin());  // the header
  return rows;
}

inline std::vector<ComplianceRow> ReadComplianceTable(const std::string& firmware_md) {
  std::vector<ComplianceRow> out;
  for (const std::vector<std::string>& c :
       TableUnder(ReadText(firmware_md), "## Protocol compliance")) {
    if (c.size() < 4) continue;
    ComplianceRow r;
    const std::vector<std::string> command = Quoted(c[0]), reply = Quoted(c[3]);
    r.command = command.empty() ? "" : command[0];
    r.sends = Quoted(c[2]);
    r.reply = reply.empty() ? "" : reply[0];
    out.push_back(r);
  }
  return out;
}

// The first column of protocol.md's command table.
inline std::vector<std::string> ProtocolCommands(const std::string& protocol_md) {
  std::vector<std::string> out;
  for (const std::vector<std::string>& c : TableUnder(ReadText(protocol_md), "## Commands")) {
    const std::vector<std::string> q = c.empty() ? std::vector<std::string>{} : Quoted(c[0]);
    if (!q.empty()) out.push_back(q[0]);
  }
  return out;
}

// Whether a reply (its payload; `block` for a sample block) matches a row's pattern.
inline bool ReplyMatches(const std::string& payload, bool block, const std::string& pattern) {
  if (pattern == "#<block>") return block;
  if (block) return false;
  std::string re;
  for (std::size_t i = 0; i < pattern.size(); ++i) {
    if (pattern[i] == '<') {
      const std::size_t end = pattern.find('>', i);
      if (end != std::string::npos) {
        re += "[^,]*";
        i = end;
        continue;
      }
    }
    if (std::string("\\^$.|?*+()[]{}").find(pattern[i]) != std::string::npos) re += '\\';
    re += pattern[i];
  }
  return std::regex_match(payload, std::regex(re));
}

}  // namespace dtg::firmware::test
