#pragma once
// A table of scalar time series (timeseries.csv): named columns, one row per output.
#include <map>
#include <string>
#include <vector>

namespace granrt {

class TimeSeries {
 public:
  explicit TimeSeries(std::vector<std::string> columns = {});
  void add_row(const std::vector<double>& row);  ///< same order as columns(); rejects NaN/Inf
  const std::vector<std::string>& columns() const { return cols_; }
  std::vector<double> column(const std::string& name) const;
  bool has(const std::string& name) const;
  size_t rows() const { return data_.size(); }
  const std::vector<double>& row(size_t i) const { return data_[i]; }
  /// CSV text: header row of column names, then rows with 17 significant digits.
  std::string csv() const;
  static TimeSeries from_csv(const std::string& text);

 private:
  std::vector<std::string> cols_;
  std::vector<std::vector<double>> data_;
};

}  // namespace granrt
