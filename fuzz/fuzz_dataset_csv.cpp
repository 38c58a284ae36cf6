// Fuzz target: a dataset CSV as `decant ml` reads it (parse_csv, then columns selected).
#include <cmath>

#include "engine/csv.hpp"
#include "fuzz/fuzz_support.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace decant;
  CsvTable table;
  try {
    table = parse_csv(fuzz::bytes(data, size), "fuzz.csv");
  } catch (const CsvError&) {
    return 0;
  }
  FUZZ_CHECK(!table.columns.empty());
  for (const auto& row : table.rows) {
    FUZZ_CHECK(row.size() == table.columns.size());
    for (const double v : row) FUZZ_CHECK(std::isfinite(v));
  }
  const std::vector<double> all = table.select(table.columns);
  FUZZ_CHECK(all.size() == table.rows.size() * table.columns.size());
  try {
    table.select({"no such column"});
    FUZZ_CHECK(table.has_column("no such column"));
  } catch (const CsvError&) {
  }
  // What is written reads back to the same table.
  const CsvTable again = parse_csv(format_csv(table), "again.csv");
  FUZZ_CHECK(again.columns == table.columns && again.rows == table.rows);
  return 0;
}
