#include "core/csv.h"

#include <fmt/format.h>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <limits>
#include <sstream>

#include "core/atomic_file.h"
#include "core/error.h"

namespace hrlq {

std::string FormatDouble(double v) { return std::isnan(v) ? "NaN" : fmt::format("{}", v); }

CsvCell::CsvCell(double v) : text_(FormatDouble(v)) {}

CsvWriter::CsvWriter(std::ostream& out, std::vector<std::string> header, Text text, bool header_written)
    : out_(out), header_(std::move(header)), text_(text) {
  if (header_written) return;
  for (size_t i = 0; i < header_.size(); ++i) out_ << (i ? "," : "") << header_[i];
  out_ << '\n';
}

void CsvWriter::Row(std::span<const double> values) {
  HRLQ_CHECK(values.size() == header_.size(), "CSV row width differs from header");
  std::string line;
  line.reserve(values.size() * 12);
  for (size_t i = 0; i < values.size(); ++i) {
    if (i) line.push_back(',');
    if (std::isnan(values[i]))
      line += "NaN";
    else
      fmt::format_to(std::back_inserter(line), "{}", values[i]);
  }
  line.push_back('\n');
  out_ << line;
}

void CsvWriter::Row(const std::vector<CsvCell>& cells) {
  HRLQ_CHECK(cells.size() == header_.size(), "CSV row width differs from header");
  std::string line;
  for (size_t i = 0; i < cells.size(); ++i) {
    if (i) line.push_back(',');
    const std::string& t = cells[i].text();
    const bool quote =
        cells[i].is_text() && (text_ == Text::kQuoted || t.find_first_of(",\"\n\r") != std::string::npos);
    if (quote) {
      line.push_back('"');
      for (char c : t) {
        if (c == '"') line.push_back('"');
        line.push_back(c);
      }
      line.push_back('"');
    } else {
      line += t;
    }
  }
  line.push_back('\n');
  out_ << line;
}

size_t CsvTable::Column(const std::string& name) const {
  for (size_t i = 0; i < header.size(); ++i)
    if (header[i] == name) return i;
  throw InputError(source, 1, name, "missing column");
}

bool CsvTable::HasColumn(const std::string& name) const {
  for (const auto& h : header)
    if (h == name) return true;
  return false;
}

const std::string& CsvTable::Text(size_t row, const std::string& column) const {
  for (size_t i = 0; i < text_columns.size(); ++i)
    if (text_columns[i] == column) return text_rows.at(row).at(i);
  throw InputError(source, 1, column, "missing text column");
}

std::string TrimCsvSpace(std::string s) {
  const char* ws = " \t\r";
  s.erase(0, s.find_first_not_of(ws));
  s.erase(s.find_last_not_of(ws) + 1);
  return s;
}

namespace {
std::string Trim(std::string s) { return TrimCsvSpace(std::move(s)); }
std::vector<std::string> SplitComma(const std::string& line) {
  std::vector<std::string> out;
  std::string cell;
  std::istringstream ss(line);
  while (std::getline(ss, cell, ',')) out.push_back(Trim(cell));
  if (!line.empty() && line.back() == ',') out.push_back("");
  return out;
}
}  // namespace

CsvTable ParseNumericCsv(const std::string& text, const std::string& source, const std::vector<std::string>& required,
                         const std::vector<std::string>& nan_allowed, const std::vector<std::string>& text_columns,
                         const std::function<bool(const std::string&)>& wanted) {
  return ParseNumericCsv(text, source, CsvSchema{required, nan_allowed, {}, text_columns, wanted, false});
}

CsvTable ParseNumericCsv(const std::string& text, const std::string& source, const CsvSchema& schema) {
  const auto& [required, nan_allowed, inf_allowed, text_columns, wanted, any_nonfinite] = schema;
  const auto listed = [](const std::vector<std::string>& names, const std::string& h) {
    return std::find(names.begin(), names.end(), h) != names.end();
  };
  std::vector<bool> nan_ok, inf_ok, parsed;
  std::vector<int> text_slot;  // per column: index into t.text_columns, or -1
  CsvTable t;
  t.source = source;
  constexpr std::string_view kBom = "\xEF\xBB\xBF";
  std::istringstream in(text.compare(0, kBom.size(), kBom) == 0 ? text.substr(kBom.size()) : text);
  std::string line;
  int lineno = 0;
  bool have_header = false;
  while (std::getline(in, line)) {
    ++lineno;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (Trim(line).empty() || Trim(line)[0] == '#') continue;
    auto cells = SplitComma(line);
    if (!have_header) {
      t.header = cells;
      for (size_t i = 0; i < cells.size(); ++i) {
        if (cells[i].empty()) throw InputError(source, lineno, "", "empty column name in header");
        for (size_t j = 0; j < i; ++j)
          if (cells[j] == cells[i]) throw InputError(source, lineno, cells[i], "duplicate column");
      }
      have_header = true;
      for (const auto& h : t.header) {
        inf_ok.push_back(any_nonfinite || listed(inf_allowed, h));
        nan_ok.push_back(inf_ok.back() || listed(nan_allowed, h));
        parsed.push_back(!wanted || wanted(h) || listed(required, h) || inf_ok.back());
        const bool is_text = listed(text_columns, h);
        text_slot.push_back(is_text ? static_cast<int>(t.text_columns.size()) : -1);
        if (is_text) t.text_columns.push_back(h);
      }
      continue;
    }
    if (cells.size() != t.header.size())
      throw InputError(source, lineno, "", fmt::format("expected {} cells, found {}", t.header.size(), cells.size()));
    std::vector<double> row(cells.size());
    std::vector<std::string> text_row(t.text_columns.size());
    for (size_t i = 0; i < cells.size(); ++i) {
      const std::string& c = cells[i];
      if (text_slot[i] >= 0) {
        text_row[text_slot[i]] = c;
        row[i] = std::numeric_limits<double>::quiet_NaN();
        continue;
      }
      if (!parsed[i]) {
        row[i] = std::numeric_limits<double>::quiet_NaN();
        continue;
      }
      double v = 0;
      auto [ptr, ec] = std::from_chars(c.data(), c.data() + c.size(), v);
      if (c.empty() || ec != std::errc() || ptr != c.data() + c.size())
        throw InputError(source, lineno, t.header[i], "not a number: '" + c + "'");
      if (!std::isfinite(v) && !(std::isnan(v) ? nan_ok[i] : inf_ok[i]))
        throw InputError(source, lineno, t.header[i], "not finite: " + c);
      row[i] = v;
    }
    t.rows.push_back(std::move(row));
    t.text_rows.push_back(std::move(text_row));
    t.line_of_row.push_back(lineno);
  }
  if (!have_header) throw InputError(source, 0, "", "empty file: no header row");
  for (const auto& r : required) t.Column(r);
  return t;
}

CsvTable ReadNumericCsv(const std::filesystem::path& path, const std::vector<std::string>& required,
                        const std::vector<std::string>& nan_allowed, const std::vector<std::string>& text_columns) {
  return ParseNumericCsv(ReadFileOrThrow(path, InputKind::kTable), path.string(), required, nan_allowed, text_columns);
}

CsvTable ReadNumericCsv(const std::filesystem::path& path, const CsvSchema& schema) {
  return ParseNumericCsv(ReadFileOrThrow(path, InputKind::kTable), path.string(), schema);
}

}  // namespace hrlq
