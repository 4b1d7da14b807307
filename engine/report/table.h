// A table as data: a header and rows of cells, what the Markdown reports and the figures are
// both made from.
#pragma once

#include <string>
#include <vector>

namespace pushbench {

struct Table {
  std::vector<std::string> header;
  std::vector<std::vector<std::string>> rows;  // each as long as the header
};

/// GitHub Markdown: "| a | b |", a "|---|---|" line, then the rows; each line ends in '\n'.
std::string markdown(const Table& table);

/// Tables of the same rows (the same first column, in the first table's order) side by side,
/// each row's cells after the first appended in the tables' order: the blocks a report prints
/// three objects at a time, as one table.
Table side_by_side(const std::vector<Table>& blocks);

/// Percent of `ok` in `n`, rounded to a whole number ("-" when n is 0).
std::string percent(int ok, int n);
/// `value` with `digits` decimals.
std::string fixed(double value, int digits);

}  // namespace pushbench
