// Telemetry of the closed loop: named channels of doubles, one row per sample, each channel a
// fixed number of columns. Rows are appended NaN-filled and written in place, so a quantity
// that is not estimated at some sample simply stays NaN.
#pragma once

#include <Eigen/Core>
#include <cstddef>
#include <limits>
#include <string>
#include <vector>

namespace snaphover {

class TelemetryTable {
 public:
  struct Channel {
    std::string name;
    int cols = 1;
    std::vector<double> data;  // rows x cols, row-major
  };

  // Adds a channel (before the first row) and returns its id.
  int add(const std::string& name, int cols = 1) {
    channels_.push_back({name, cols, {}});
    return static_cast<int>(channels_.size()) - 1;
  }
  void reserve(std::size_t rows) {
    for (auto& c : channels_) c.data.reserve(rows * static_cast<std::size_t>(c.cols));
  }
  // Appends one NaN-filled row to every channel.
  void new_row() {
    for (auto& c : channels_) c.data.resize(c.data.size() + static_cast<std::size_t>(c.cols), kNaN);
    ++rows_;
  }
  // The current (last) row of a channel.
  double* row(int id) {
    auto& c = channels_[static_cast<std::size_t>(id)];
    return c.data.data() + c.data.size() - static_cast<std::size_t>(c.cols);
  }
  void set(int id, double value) { row(id)[0] = value; }
  template <typename Vector>
  void set_vector(int id, const Vector& v) {
    double* r = row(id);
    for (int k = 0; k < channels_[static_cast<std::size_t>(id)].cols; ++k) r[k] = v[k];
  }
  // Records: a struct that lists its fields once, as visit(f) calling f(name, field) for each
  // double or fixed-size Eigen vector (sim/records.hpp). add_channels declares a channel per
  // field, append writes one row of them, in that order.
  template <typename Record>
  void add_channels(const Record& record) {
    record.visit([this](const char* name, const auto& field) { add(name, columns(field)); });
  }
  template <typename Record>
  void append(const Record& record) {
    new_row();
    int id = 0;
    record.visit([this, &id](const char*, const auto& field) { write(id++, field); });
  }

  std::size_t rows() const { return rows_; }
  const std::vector<Channel>& channels() const { return channels_; }
  void clear() {
    for (auto& c : channels_) c.data.clear();
    rows_ = 0;
  }

  static constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

 private:
  static int columns(double) { return 1; }
  template <int N>
  static int columns(const Eigen::Matrix<double, N, 1>&) { return N; }
  void write(int id, double value) { set(id, value); }
  template <int N>
  void write(int id, const Eigen::Matrix<double, N, 1>& v) {
    double* r = row(id);
    for (int k = 0; k < N; ++k) r[k] = v[k];
  }

  std::vector<Channel> channels_;
  std::size_t rows_ = 0;
};

}  // namespace snaphover
