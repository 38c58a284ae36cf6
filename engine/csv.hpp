// Engine: numeric CSV tables with a header row, read strictly (a missing column, a
// non-number or NaN is an error naming the file, row and column) and written atomically.
#pragma once

#include <cstddef>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

namespace decant {

class CsvError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct CsvTable {
  std::vector<std::string> columns;
  std::vector<std::vector<double>> rows;  // rows[r][c], every row as long as `columns`

  std::size_t column_index(const std::string& name) const;  // throws CsvError if absent
  bool has_column(const std::string& name) const;
  // The named columns of every row, as a row-major matrix (rows x names.size()).
  std::vector<double> select(const std::vector<std::string>& names) const;
  std::string source = "<memory>";
};

// Reads a CSV file whose first line names the columns and whose other lines hold finite
// numbers. Blank lines and a leading UTF-8 byte-order mark are skipped. Rows are numbered
// as lines of the file in messages. A file over limits::kCsvFileBytes is refused unread.
CsvTable read_csv(const std::string& path);
CsvTable parse_csv(std::string_view text, const std::string& source);
// Writes with full float precision ("%.17g"), atomically.
void write_csv(const std::string& path, const CsvTable& table);
std::string format_csv(const CsvTable& table);

// Splits "a,b,c" into names (no empty names allowed).
std::vector<std::string> split_names(const std::string& list);

}  // namespace decant
