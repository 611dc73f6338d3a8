// Numeric CSV tables: a header row of column names, then rows of numbers. Reading fails with the
// file and line of the first problem (missing column, not a number, a row of the wrong length);
// empty fields read as NaN where a column allows it.
#pragma once

#include <cstddef>
#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

namespace hs {

struct CsvTable {
  std::string source;
  std::vector<std::string> columns;
  std::vector<std::vector<double>> rows;  ///< NaN for empty fields
  std::vector<int> lines;                 ///< the file line of each row (1-based)

  /// Index of a column, or -1.
  int column(std::string_view name) const;
};

/// Parses CSV text. `required` columns must exist; empty fields are only allowed in columns named in
/// `optional_values` (they read as NaN). Throws InputError with source and line.
CsvTable parse_csv(std::string_view text, const std::string& source, const std::vector<std::string>& required,
                   const std::vector<std::string>& optional_values = {});
CsvTable read_csv(const std::filesystem::path& file, const std::vector<std::string>& required,
                  const std::vector<std::string>& optional_values = {});

/// A number for a CSV field: shortest exact text, empty for NaN.
std::string csv_number(double x);

}  // namespace hs
