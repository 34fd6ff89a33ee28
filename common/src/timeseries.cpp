// TimeSeries: the timeseries.csv table.
#include "granrt/timeseries.hpp"

#include <cmath>
#include <cstdio>
#include <sstream>
#include <stdexcept>

#include "granrt/errors.hpp"

namespace granrt {

TimeSeries::TimeSeries(std::vector<std::string> columns) : cols_(std::move(columns)) {}

void TimeSeries::add_row(const std::vector<double>& row) {
  if (row.size() != cols_.size()) throw std::logic_error("TimeSeries: row size does not match the columns");
  for (size_t j = 0; j < row.size(); ++j)
    if (!std::isfinite(row[j]))
      throw RunError("non-finite value in time series column '" + cols_[j] + "' at t = " +
                     (row.empty() ? std::string("?") : std::to_string(row[0])));
  data_.push_back(row);
}

bool TimeSeries::has(const std::string& name) const {
  for (const auto& c : cols_)
    if (c == name) return true;
  return false;
}

std::vector<double> TimeSeries::column(const std::string& name) const {
  for (size_t j = 0; j < cols_.size(); ++j)
    if (cols_[j] == name) {
      std::vector<double> out;
      out.reserve(data_.size());
      for (const auto& r : data_) out.push_back(r[j]);
      return out;
    }
  throw std::out_of_range("TimeSeries: no column '" + name + "'");
}

std::string TimeSeries::csv() const {
  std::string out;
  for (size_t j = 0; j < cols_.size(); ++j) out += (j ? "," : "") + cols_[j];
  out += "\n";
  char buf[40];
  for (const auto& r : data_) {
    for (size_t j = 0; j < r.size(); ++j) {
      std::snprintf(buf, sizeof buf, "%.17g", r[j]);
      if (j) out += ",";
      out += buf;
    }
    out += "\n";
  }
  return out;
}

TimeSeries TimeSeries::from_csv(const std::string& text) {
  std::istringstream is(text);
  std::string line;
  if (!std::getline(is, line)) throw InputError("timeseries.csv: empty");
  std::vector<std::string> cols;
  {
    std::istringstream ls(line);
    std::string c;
    while (std::getline(ls, c, ',')) cols.push_back(c);
  }
  TimeSeries ts(cols);
  size_t lineno = 1;
  while (std::getline(is, line)) {
    ++lineno;
    if (line.empty()) continue;
    std::vector<double> row;
    std::istringstream ls(line);
    std::string c;
    while (std::getline(ls, c, ',')) {
      char* end = nullptr;
      double v = std::strtod(c.c_str(), &end);
      if (c.empty() || end != c.c_str() + c.size() || !std::isfinite(v))
        throw InputError("timeseries.csv line " + std::to_string(lineno) + ": not a finite number: '" + c + "'");
      row.push_back(v);
    }
    if (row.size() != cols.size())
      throw InputError("timeseries.csv line " + std::to_string(lineno) + ": " + std::to_string(row.size()) +
                       " values for " + std::to_string(cols.size()) + " columns");
    ts.add_row(row);
  }
  return ts;
}

}  // namespace granrt
