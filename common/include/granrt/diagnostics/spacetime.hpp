#pragma once
// The space-time diagram c_bar(x, t): one row of the depth-averaged
// concentration per output time, with the running onset and wavelength.
#include <cstddef>
#include <vector>

namespace granrt::diag {

class SpaceTime {
 public:
  explicit SpaceTime(double W = 1.0) : W_(W) {}
  void add(double t, const std::vector<double>& c_bar);
  const std::vector<double>& times() const { return t_; }
  const std::vector<std::vector<double>>& rows() const { return rows_; }
  /// Flattened rows (n_times x nx), row-major, for HDF5.
  std::vector<double> flat() const;
  std::size_t nx() const { return rows_.empty() ? 0 : rows_.front().size(); }
  double W() const { return W_; }

 private:
  double W_;
  std::vector<double> t_;
  std::vector<std::vector<double>> rows_;
};

}  // namespace granrt::diag
