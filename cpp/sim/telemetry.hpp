// Telemetry of the closed loop: named channels, one row per sample, each channel a fixed shape
// of one element type per row (doubles, ints, or the bytes of an image). A row is appended
// whole from a record; a field the record leaves NaN (a quantity not estimated at that sample)
// stays NaN.
#pragma once

#include <Eigen/Core>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <limits>
#include <memory>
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

// A table of telemetry: channels declared from a record (sim/records.hpp), then whole rows
// appended. A row never changes once appended, and the rows a share() hands out never move: a
// reader keeps them (read-only, without a copy) for as long as it likes, while the table goes on
// appending (a channel that must grow past its reserve while shared grows into a new buffer, the
// reader keeping the old). The table has no lock of its own: its owner guards append() and
// share() with one (ClosedLoop: shared_).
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
  // The rows of one channel at the time of a share(): `rows` rows from `data` (in the element
  // type of owner->values), kept alive and unchanged by `owner` however the table goes on. Read
  // only data and rows: owner->values may be growing past them on another thread.
  struct SharedChannel {
    std::shared_ptr<const Channel> owner;
    const void* data = nullptr;
    std::size_t rows = 0;
  };

  TelemetryTable() = default;
  // A copy has the rows so far in storage of its own.
  TelemetryTable(const TelemetryTable& other) : rows_(other.rows_) {
    channels_.reserve(other.channels_.size());
    for (const auto& c : other.channels_) channels_.push_back(std::make_shared<Channel>(*c));
  }
  TelemetryTable& operator=(const TelemetryTable& other) {
    if (this != &other) *this = TelemetryTable(other);
    return *this;
  }
  TelemetryTable(TelemetryTable&&) noexcept = default;
  TelemetryTable& operator=(TelemetryTable&&) noexcept = default;

  // Records: a struct that lists its fields once, as visit(f) calling f(name, field) for each
  // double, fixed-size Eigen vector of doubles, int or ImageView (sim/records.hpp). add_channels
  // declares a channel per field (an ImageView's shape is the prototype's rows x cols), before
  // the first row; append writes one row of them, in that order.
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
  // The bytes one row of a record's channels takes (a prototype gives the images' size), and
  // one row of this table's.
  template <typename Record>
  static std::size_t row_bytes(const Record& prototype) {
    std::size_t bytes = 0;
    prototype.visit([&bytes](const char*, const auto& field) { bytes += field_bytes(field); });
    return bytes;
  }
  std::size_t row_bytes() const {
    std::size_t bytes = 0;
    for (const auto& c : channels_)
      std::visit([&](const auto& v) { bytes += sizeof(typename std::decay_t<decltype(v)>::value_type) * c->cols; },
                 c->values);
    return bytes;
  }
  // Room for `rows` rows in every channel, so that appending up to them never moves the rows.
  void reserve(std::size_t rows) {
    for (auto& c : channels_) {
      const std::size_t n = rows * static_cast<std::size_t>(c->cols);
      if (std::visit([&](const auto& v) { return v.capacity() >= n; }, c->values)) continue;
      unshare(c);
      std::visit([&](auto& v) { v.reserve(n); }, c->values);
    }
  }

  std::size_t rows() const { return rows_; }
  std::size_t channel_count() const { return channels_.size(); }
  const Channel& channel(std::size_t i) const { return *channels_[i]; }
  // The channel of that name, or null.
  const Channel* find(const std::string& name) const {
    for (const auto& c : channels_)
      if (c->name == name) return c.get();
    return nullptr;
  }
  // Every channel's rows so far, for a reader to keep without a copy (see SharedChannel).
  std::vector<SharedChannel> share() const {
    std::vector<SharedChannel> out;
    out.reserve(channels_.size());
    for (const auto& c : channels_) {
      const void* data = std::visit([](const auto& v) -> const void* { return v.data(); }, c->values);
      out.push_back({c, data, rows_});
    }
    return out;
  }
  void clear() {
    for (auto& c : channels_) {
      if (c.use_count() > 1) {  // the rows stay the readers'; the table starts a new buffer
        auto fresh = std::make_shared<Channel>(Channel{c->name, c->cols, c->shape, {}});
        std::visit([&](const auto& v) { fresh->values = std::decay_t<decltype(v)>{}; }, c->values);
        c = std::move(fresh);
      } else {
        std::visit([](auto& v) { v.clear(); }, c->values);
      }
    }
    rows_ = 0;
  }

  static constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

 private:
  static std::size_t field_bytes(double) { return sizeof(double); }
  template <int N>
  static std::size_t field_bytes(const Eigen::Matrix<double, N, 1>&) {
    return N * sizeof(double);
  }
  static std::size_t field_bytes(int) { return sizeof(int); }
  static std::size_t field_bytes(const ImageView& image) {
    return static_cast<std::size_t>(image.rows) * static_cast<std::size_t>(image.cols);
  }

  // A channel a reader shares is copied before it is changed in a way that would move its rows.
  static void unshare(std::shared_ptr<Channel>& c) {
    if (c.use_count() > 1) c = std::make_shared<Channel>(*c);
  }
  int add_channel(const std::string& name, std::vector<int> shape, Values values) {
    if (rows_ > 0) throw std::logic_error("telemetry channel " + name + " declared after the first row");
    int cols = 1;
    for (int n : shape) cols *= n;
    channels_.push_back(std::make_shared<Channel>(Channel{name, cols, std::move(shape), std::move(values)}));
    return static_cast<int>(channels_.size()) - 1;
  }
  void declare(const char* name, double) { add_channel(name, {}, std::vector<double>{}); }
  template <int N>
  void declare(const char* name, const Eigen::Matrix<double, N, 1>&) {
    add_channel(name, {N}, std::vector<double>{});
  }
  void declare(const char* name, int) { add_channel(name, {}, std::vector<int>{}); }
  void declare(const char* name, const ImageView& image) {
    add_channel(name, {image.rows, image.cols}, std::vector<std::uint8_t>{});
  }

  // Appends one row to every channel: NaN in the doubles, zero in the ints and bytes.
  void new_row() {
    for (auto& c : channels_) {
      const std::size_t cols = static_cast<std::size_t>(c->cols);
      if (std::visit([&](const auto& v) { return v.size() + cols > v.capacity(); }, c->values)) unshare(c);
      std::visit(
          [&](auto& v) {
            using T = typename std::decay_t<decltype(v)>::value_type;
            if constexpr (std::is_same_v<T, double>)
              v.resize(v.size() + cols, kNaN);
            else
              v.resize(v.size() + cols, T(0));
          },
          c->values);
    }
    ++rows_;
  }
  // The new (last) row of a channel, in its element type.
  template <typename T>
  T* last_row(int id) {
    Channel& c = *channels_[static_cast<std::size_t>(id)];
    auto& v = std::get<std::vector<T>>(c.values);
    return v.data() + v.size() - static_cast<std::size_t>(c.cols);
  }
  void write(int id, double value) { last_row<double>(id)[0] = value; }
  template <int N>
  void write(int id, const Eigen::Matrix<double, N, 1>& v) {
    double* r = last_row<double>(id);
    for (int k = 0; k < N; ++k) r[k] = v[k];
  }
  void write(int id, int value) { last_row<int>(id)[0] = value; }
  void write(int id, const ImageView& image) {
    const Channel& c = *channels_[static_cast<std::size_t>(id)];
    if (image.rows * image.cols != c.cols)
      throw std::logic_error("telemetry channel " + c.name + ": an image of " + std::to_string(image.rows) + " x " +
                             std::to_string(image.cols) + " px does not fit its " + std::to_string(c.cols) + " values");
    if (c.cols > 0) std::memcpy(last_row<std::uint8_t>(id), image.pixels, static_cast<std::size_t>(c.cols));
  }

  // Shared with the readers of share(): a channel is written only while the table holds it.
  std::vector<std::shared_ptr<Channel>> channels_;
  std::size_t rows_ = 0;
};

}  // namespace snaphover
