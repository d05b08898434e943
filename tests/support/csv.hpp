#pragma once
// A small CSV reader for the tests of `zmpc walk`: they check its outputs from the
// files alone.

#include <map>
#include <string>
#include <vector>

namespace zmpc::test {

struct Csv {
  std::vector<std::string> header;
  std::vector<std::vector<std::string>> rows;
  std::map<std::string, std::size_t> index;

  std::size_t size() const { return rows.size(); }
  bool has(const std::string& column) const { return index.count(column) != 0; }
  const std::string& text(std::size_t row, const std::string& column) const;
  double num(std::size_t row, const std::string& column) const;
};

/// Reads a comma-separated file with a header line (no quoting: the outputs need none).
/// Throws std::runtime_error on a missing file or a row of the wrong width.
Csv read_csv(const std::string& path);

}  // namespace zmpc::test
