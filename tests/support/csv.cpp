#include "csv.hpp"

#include <cstdlib>
#include <fstream>
#include <sstream>
#include <stdexcept>

namespace zmpc::test {
namespace {

std::vector<std::string> split(const std::string& line) {
  std::vector<std::string> out;
  std::string field;
  std::istringstream in(line);
  while (std::getline(in, field, ',')) out.push_back(field);
  if (!line.empty() && line.back() == ',') out.emplace_back();
  return out;
}

}  // namespace

const std::string& Csv::text(std::size_t row, const std::string& column) const {
  const auto it = index.find(column);
  if (it == index.end()) throw std::runtime_error("no column " + column);
  return rows.at(row).at(it->second);
}

double Csv::num(std::size_t row, const std::string& column) const {
  const std::string& s = text(row, column);
  char* end = nullptr;
  const double v = std::strtod(s.c_str(), &end);
  if (s.empty() || end != s.c_str() + s.size())
    throw std::runtime_error("row " + std::to_string(row) + " column " + column + ": '" + s +
                             "' is not a number");
  return v;
}

Csv read_csv(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error(path + ": cannot open");
  Csv csv;
  std::string line;
  if (!std::getline(in, line)) throw std::runtime_error(path + ": empty");
  csv.header = split(line);
  for (std::size_t i = 0; i < csv.header.size(); ++i) csv.index[csv.header[i]] = i;
  while (std::getline(in, line)) {
    csv.rows.push_back(split(line));
    if (csv.rows.back().size() != csv.header.size())
      throw std::runtime_error(path + ": row " + std::to_string(csv.rows.size()) + " has " +
                               std::to_string(csv.rows.back().size()) + " fields, not " +
                               std::to_string(csv.header.size()));
  }
  return csv;
}

}  // namespace zmpc::test
