#include "hs/io/csv.hpp"

#include "hs/common/error.hpp"
#include "hs/params/schema.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <fstream>
#include <sstream>

namespace hs {

namespace {

std::string trim(std::string_view s) {
  const auto b = s.find_first_not_of(" \t\r");
  if (b == std::string_view::npos) return {};
  const auto e = s.find_last_not_of(" \t\r");
  return std::string(s.substr(b, e - b + 1));
}

std::vector<std::string> split(std::string_view line) {
  std::vector<std::string> out;
  std::size_t start = 0;
  while (true) {
    const auto comma = line.find(',', start);
    out.push_back(trim(line.substr(start, comma == std::string_view::npos ? std::string_view::npos : comma - start)));
    if (comma == std::string_view::npos) break;
    start = comma + 1;
  }
  return out;
}

}  // namespace

int CsvTable::column(std::string_view name) const {
  const auto it = std::find(columns.begin(), columns.end(), name);
  return it == columns.end() ? -1 : static_cast<int>(it - columns.begin());
}

CsvTable parse_csv(std::string_view text, const std::string& source, const std::vector<std::string>& required,
                   const std::vector<std::string>& optional_values) {
  CsvTable t;
  t.source = source;
  std::size_t pos = 0;
  int line_no = 0;
  bool header = false;
  while (pos <= text.size()) {
    const auto nl = text.find('\n', pos);
    const std::string_view line = text.substr(pos, nl == std::string_view::npos ? std::string_view::npos : nl - pos);
    pos = nl == std::string_view::npos ? text.size() + 1 : nl + 1;
    ++line_no;
    const std::string stripped = trim(line);
    if (stripped.empty() || stripped.front() == '#') continue;
    const auto fields = split(line);
    if (!header) {
      t.columns = fields;
      for (const auto& r : required)
        if (t.column(r) < 0) {
          std::string cols;
          for (const auto& c : required) cols += (cols.empty() ? "" : ",") + c;
          throw InputError({source, line_no}, "missing column '" + r + "' (needed: " + cols + ")");
        }
      header = true;
      continue;
    }
    if (fields.size() != t.columns.size()) {
      throw InputError({source, line_no}, "expected " + std::to_string(t.columns.size()) + " fields, got " +
                                               std::to_string(fields.size()));
    }
    std::vector<double> row(fields.size());
    for (std::size_t i = 0; i < fields.size(); ++i) {
      const std::string& f = fields[i];
      if (f.empty()) {
        if (std::find(optional_values.begin(), optional_values.end(), t.columns[i]) == optional_values.end())
          throw InputError({source, line_no}, "column '" + t.columns[i] + "' is empty (a number is needed)");
        row[i] = std::nan("");
        continue;
      }
      double x = 0;
      const auto [end, ec] = std::from_chars(f.data(), f.data() + f.size(), x);
      if (ec != std::errc() || end != f.data() + f.size() || !std::isfinite(x))
        throw InputError({source, line_no}, "column '" + t.columns[i] + "': '" + f + "' is not a number");
      row[i] = x;
    }
    t.rows.push_back(std::move(row));
    t.lines.push_back(line_no);
  }
  if (!header) throw InputError({source, 1}, "empty file: expected a header row of column names");
  return t;
}

CsvTable read_csv(const std::filesystem::path& file, const std::vector<std::string>& required,
                  const std::vector<std::string>& optional_values) {
  std::ifstream in(file, std::ios::binary);
  if (!in) throw InputError({file.string()}, "cannot open file");
  std::stringstream ss;
  ss << in.rdbuf();
  return parse_csv(ss.str(), file.string(), required, optional_values);
}

std::string csv_number(double x) { return std::isfinite(x) ? format_number(x) : std::string(); }

}  // namespace hs
