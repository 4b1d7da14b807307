#include "engine/report/table.h"

#include <cmath>
#include <cstdio>
#include <map>

namespace pushbench {

std::string markdown(const Table& table) {
  std::string md = "|";
  for (const auto& h : table.header) md += " " + h + " |";
  md += "\n|";
  for (size_t i = 0; i < table.header.size(); ++i) md += "---|";
  md += "\n";
  for (const auto& row : table.rows) {
    md += "|";
    for (const auto& cell : row) md += " " + cell + " |";
    md += "\n";
  }
  return md;
}

Table side_by_side(const std::vector<Table>& blocks) {
  Table out;
  std::map<std::string, size_t> row_of;  // first cell -> row of `out`
  for (const Table& b : blocks) {
    if (out.header.empty() && !b.header.empty()) out.header.push_back(b.header[0]);
    if (!b.header.empty())
      out.header.insert(out.header.end(), b.header.begin() + 1, b.header.end());
    for (const auto& row : b.rows) {
      if (row.empty()) continue;
      auto [it, fresh] = row_of.try_emplace(row[0], out.rows.size());
      if (fresh) out.rows.push_back({row[0]});
      auto& r = out.rows[it->second];
      r.insert(r.end(), row.begin() + 1, row.end());
    }
  }
  return out;
}

std::string percent(int ok, int n) {
  return n == 0 ? "-" : std::to_string(static_cast<int>(std::lround(100.0 * ok / n)));
}

std::string fixed(double value, int digits) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.*f", digits, value);
  return buf;
}

}  // namespace pushbench
