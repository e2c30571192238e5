#pragma once
// CSV in and out. One header row, one observation per row, SI units.
//
// Numbers are written in the shortest form that reads back to the same double
// (fmt's "{}"), so a CSV round trip is bit-exact and two runs can be compared
// with cmp. A missing value is "NaN" (the one spelling every writer uses;
// the reader takes any case, so files written with "nan" still read);
// infinities are "inf" and "-inf".
#include <filesystem>
#include <functional>
#include <ostream>
#include <span>
#include <string>
#include <type_traits>
#include <vector>

namespace hrlq {

// One cell of a row: a number (FormatDouble), an integer, or text (a name,
// a method, a stage).
class CsvCell {
 public:
  CsvCell(double v);  // NOLINT(google-explicit-constructor): a row is a list of cells
  template <class I, std::enable_if_t<std::is_integral_v<I> && !std::is_same_v<I, bool>, int> = 0>
  CsvCell(I v) : text_(std::to_string(v)) {}                             // NOLINT(google-explicit-constructor)
  CsvCell(std::string text) : text_(std::move(text)), is_text_(true) {}  // NOLINT(google-explicit-constructor)
  CsvCell(const char* text) : CsvCell(std::string(text)) {}              // NOLINT(google-explicit-constructor)
  const std::string& text() const { return text_; }
  bool is_text() const { return is_text_; }

 private:
  std::string text_;
  bool is_text_ = false;
};

class CsvWriter {
 public:
  // How text cells are written: as they are (kPlain), or always between
  // double quotes (kQuoted, for a table of names that often hold commas). A
  // text with a comma, a quote or a line break is quoted either way, with ""
  // for a quote (RFC 4180; ReadNumericCsv does not split such cells).
  enum class Text { kPlain, kQuoted };
  // Writes the header row unless `header_written` (appending to a file that
  // has it).
  CsvWriter(std::ostream& out, std::vector<std::string> header, Text text = Text::kPlain, bool header_written = false);
  void Row(std::span<const double> values);
  void Row(const std::vector<CsvCell>& cells);
  size_t columns() const { return header_.size(); }

 private:
  std::ostream& out_;
  std::vector<std::string> header_;
  Text text_;
};

// A numeric CSV table read from a file. Every cell must parse as a finite
// number; errors name the file, the line and the column.
struct CsvTable {
  std::string source;                     // file name, for error messages
  std::vector<std::string> header;        // column names
  std::vector<std::vector<double>> rows;  // rows x columns
  std::vector<int> line_of_row;           // 1-based file line of each row

  // Columns read as text (ParseNumericCsv's text_columns that the file
  // has), and per row their cells in that order; their numeric cells are NaN.
  std::vector<std::string> text_columns;
  std::vector<std::vector<std::string>> text_rows;

  // Index of a column; throws InputError naming the file if absent.
  size_t Column(const std::string& name) const;
  bool HasColumn(const std::string& name) const;
  // The text of a text column's cell; throws InputError if `column` was not
  // read as text.
  const std::string& Text(size_t row, const std::string& column) const;
};

// What a numeric CSV reader expects of a file's columns.
struct CsvSchema {
  std::vector<std::string> required;     // must exist
  std::vector<std::string> nan_allowed;  // may hold NaN (a missing value)
  // May hold NaN and +-inf ("inf", as the aggregates write a seed that never
  // reached the goal).
  std::vector<std::string> inf_allowed;
  // Kept as text (names such as a method or a stage); their numeric cells are NaN.
  std::vector<std::string> text;
  // When set, only the columns it accepts (and the required and text ones)
  // are parsed; the others are ignored (their cells read as NaN, whatever they hold).
  std::function<bool(const std::string&)> wanted;
  // Every column may hold NaN and +-inf (a generic reader of the project's
  // tables, which does not know their columns: the Python module's).
  bool any_nonfinite = false;
};

// Reads a numeric CSV. `required` columns must exist; every cell must be a
// finite number, except that the columns in `nan_allowed` may hold NaN ("nan",
// as CsvWriter writes a missing value), and the columns in `text_columns`
// (names such as a method or a stage, e.g. in an experiment's aggregates) are
// kept as text. A UTF-8 byte order mark (spreadsheet exports) is skipped.
// With `wanted`, only the columns it accepts (and the required and text ones)
// are parsed; the others are ignored (their cells read as NaN, whatever they hold).
// The CsvSchema forms add columns that may be infinite.
CsvTable ReadNumericCsv(const std::filesystem::path& path, const std::vector<std::string>& required = {},
                        const std::vector<std::string>& nan_allowed = {},
                        const std::vector<std::string>& text_columns = {});
CsvTable ParseNumericCsv(const std::string& text, const std::string& source,
                         const std::vector<std::string>& required = {},
                         const std::vector<std::string>& nan_allowed = {},
                         const std::vector<std::string>& text_columns = {},
                         const std::function<bool(const std::string&)>& wanted = nullptr);
CsvTable ParseNumericCsv(const std::string& text, const std::string& source, const CsvSchema& schema);
CsvTable ReadNumericCsv(const std::filesystem::path& path, const CsvSchema& schema);

// A number as every CSV writer spells it: shortest exact form, "NaN", "inf",
// "-inf".
std::string FormatDouble(double v);

// `s` without leading and trailing spaces, tabs and carriage returns (how a
// cell or a header comment of a CSV is read).
std::string TrimCsvSpace(std::string s);

}  // namespace hrlq
