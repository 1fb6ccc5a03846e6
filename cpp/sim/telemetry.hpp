// Telemetry of the closed loop: named channels, one row per sample, each channel a fixed shape
// of one element type per row (doubles, ints, or the bytes of an image). Rows are appended
// NaN-filled (ints and bytes: zero) and written in place, so a quantity that is not estimated at
// some sample simply stays NaN.
#pragma once

#include <Eigen/Core>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <limits>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <variant>
#include <vector>

namespace snaphover {

// A camera image as a record field: rows x cols intensities, row-major. A view: the pixels
// stay the caller's and are copied when the row is appended.
struct ImageView {
  int rows = 0, cols = 0;
  const std::uint8_t* pixels = nullptr;
};

class TelemetryTable {
 public:
  // The values of a channel, rows x (the product of shape), row-major, in its element type.
  using Values = std::variant<std::vector<double>, std::vector<int>, std::vector<std::uint8_t>>;
  struct Channel {
    std::string name;
    int cols = 1;            // values per row: the product of shape
    std::vector<int> shape;  // of one row: {} a scalar, {n} an n-vector, {rows, cols} an image
    Values values;
  };

  // Adds a channel of doubles (before the first row) and returns its id: cols 1 is a scalar.
  int add(const std::string& name, int cols = 1) {
    return add_channel(name, cols == 1 ? std::vector<int>{} : std::vector<int>{cols}, std::vector<double>{});
  }
  void reserve(std::size_t rows) {
    for (auto& c : channels_)
      std::visit([&](auto& v) { v.reserve(rows * static_cast<std::size_t>(c.cols)); }, c.values);
  }
  // Appends one row to every channel: NaN in the doubles, zero in the ints and bytes.
  void new_row() {
    for (auto& c : channels_) {
      std::visit(
          [&](auto& v) {
            using T = typename std::decay_t<decltype(v)>::value_type;
            if constexpr (std::is_same_v<T, double>)
              v.resize(v.size() + static_cast<std::size_t>(c.cols), kNaN);
            else
              v.resize(v.size() + static_cast<std::size_t>(c.cols), T(0));
          },
          c.values);
    }
    ++rows_;
  }
  // The current (last) row of a channel of doubles.
  double* row(int id) {
    auto& c = channels_[static_cast<std::size_t>(id)];
    auto& v = std::get<std::vector<double>>(c.values);
    return v.data() + v.size() - static_cast<std::size_t>(c.cols);
  }
  void set(int id, double value) { row(id)[0] = value; }
  template <typename Vector>
  void set_vector(int id, const Vector& v) {
    double* r = row(id);
    for (int k = 0; k < channels_[static_cast<std::size_t>(id)].cols; ++k) r[k] = v[k];
  }
  // Records: a struct that lists its fields once, as visit(f) calling f(name, field) for each
  // double, fixed-size Eigen vector of doubles, int or ImageView (sim/records.hpp). add_channels
  // declares a channel per field (an ImageView's shape is the prototype's rows x cols), append
  // writes one row of them, in that order.
  template <typename Record>
  void add_channels(const Record& record) {
    record.visit([this](const char* name, const auto& field) { declare(name, field); });
  }
  template <typename Record>
  void append(const Record& record) {
    new_row();
    int id = 0;
    record.visit([this, &id](const char*, const auto& field) { write(id++, field); });
  }

  std::size_t rows() const { return rows_; }
  const std::vector<Channel>& channels() const { return channels_; }
  // The channel of that name, or null.
  const Channel* find(const std::string& name) const {
    for (const auto& c : channels_)
      if (c.name == name) return &c;
    return nullptr;
  }
  void clear() {
    for (auto& c : channels_) std::visit([](auto& v) { v.clear(); }, c.values);
    rows_ = 0;
  }

  static constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

 private:
  int add_channel(const std::string& name, std::vector<int> shape, Values values) {
    int cols = 1;
    for (int n : shape) cols *= n;
    channels_.push_back({name, cols, std::move(shape), std::move(values)});
    return static_cast<int>(channels_.size()) - 1;
  }
  void declare(const char* name, double) { add(name); }
  template <int N>
  void declare(const char* name, const Eigen::Matrix<double, N, 1>&) {
    add(name, N);
  }
  void declare(const char* name, int) { add_channel(name, {}, std::vector<int>{}); }
  void declare(const char* name, const ImageView& image) {
    add_channel(name, {image.rows, image.cols}, std::vector<std::uint8_t>{});
  }

  void write(int id, double value) { set(id, value); }
  template <int N>
  void write(int id, const Eigen::Matrix<double, N, 1>& v) {
    double* r = row(id);
    for (int k = 0; k < N; ++k) r[k] = v[k];
  }
  void write(int id, int value) {
    std::get<std::vector<int>>(channels_[static_cast<std::size_t>(id)].values).back() = value;
  }
  void write(int id, const ImageView& image) {
    auto& c = channels_[static_cast<std::size_t>(id)];
    if (image.rows * image.cols != c.cols)
      throw std::logic_error("telemetry channel " + c.name + ": an image of " + std::to_string(image.rows) + " x " +
                             std::to_string(image.cols) + " px does not fit its " + std::to_string(c.cols) + " values");
    auto& v = std::get<std::vector<std::uint8_t>>(c.values);
    if (c.cols > 0)
      std::memcpy(v.data() + v.size() - static_cast<std::size_t>(c.cols), image.pixels, static_cast<std::size_t>(c.cols));
  }

  std::vector<Channel> channels_;
  std::size_t rows_ = 0;
};

}  // namespace snaphover
