#include <pybind11/eigen.h>
#include <pybind11/numpy.h>
#include <pybind11/stl.h>

#include <cmath>
#include <sstream>

#include "bindings/bindings.hpp"
#include "vision/geometry.hpp"
#include "vision/loom.hpp"
#include "vision/i2a.hpp"
#include "vision/snapshot.hpp"

namespace py = pybind11;

namespace snaphover::bindings {
namespace {

// A 2-D uint8 or floating-point array -> PreparedImage (float64 is converted to float32).
PreparedImage prepare_array(const I2A& i2a, const py::array& image) {
  if (image.ndim() != 2) {
    std::ostringstream m;
    m << "image must be a 2-D array (rows, cols), got " << image.ndim() << " dimensions";
    throw py::value_error(m.str());
  }
  const py::dtype dt = image.dtype();
  if (dt.is(py::dtype::of<std::uint8_t>())) {
    auto a = py::array_t<std::uint8_t, py::array::c_style | py::array::forcecast>::ensure(image);
    const int rows = static_cast<int>(a.shape(0)), cols = static_cast<int>(a.shape(1));
    py::gil_scoped_release release;
    return i2a.prepare(a.data(), rows, cols);
  }
  if (dt.kind() == 'f') {
    auto a = py::array_t<float, py::array::c_style | py::array::forcecast>::ensure(image);
    const int rows = static_cast<int>(a.shape(0)), cols = static_cast<int>(a.shape(1));
    py::gil_scoped_release release;
    return i2a.prepare(a.data(), rows, cols);
  }
  throw py::value_error("image dtype must be uint8 or floating point, got " +
                        py::str(static_cast<py::object>(dt)).cast<std::string>());
}

py::array_t<double> grid_array(const std::vector<double>& v, int rows, int cols) {
  py::array_t<double> out({rows, cols});
  std::copy(v.begin(), v.end(), out.mutable_data());
  return out;
}

}  // namespace

void bind_vision(py::module_& m) {
  py::enum_<I2AMode>(m, "I2AMode",
                     "Which registration an I2A runs: the paper's single step, or accurate mode's coarse-to-fine "
                     "iterative registration.")
      .value("paper", I2AMode::Paper)
      .value("accurate", I2AMode::Accurate);

  py::class_<I2AParams>(m, "I2AParams",
                        "I2A settings (SPEC section 6). Defaults are the paper's snapshot settings.")
      .def(py::init<>())
      .def_readwrite("prefilter", &I2AParams::prefilter, "boxcar prefilter width N (px)")
      .def_readwrite("patch", &I2AParams::patch, "box window width P of the per-pixel solve (px)")
      .def_readwrite("shift", &I2AParams::shift, "reference shift D (px)")
      .def_readwrite("grid", &I2AParams::grid, "flow field sampled on a grid x grid of patches")
      .def_readwrite("min_gradient", &I2AParams::min_gradient,
                     "validity: rms gradient of the smaller eigen-direction (intensity/px)")
      .def_readwrite("min_eigen_ratio", &I2AParams::min_eigen_ratio,
                     "validity: smaller / larger eigenvalue of the gradient matrix")
      .def_readwrite("mode", &I2AParams::mode, "paper: single step; accurate: coarse-to-fine iterations")
      .def_property(
          "iterate",
          [](const I2AParams& p) {
            warn_renamed("I2AParams.iterate", "I2AParams.mode");
            return p.coarse_to_fine();
          },
          [](I2AParams& p, bool accurate) {
            warn_renamed("I2AParams.iterate", "I2AParams.mode");
            p.mode = accurate ? I2AMode::Accurate : I2AMode::Paper;
          },
          "deprecated: mode (True is I2AMode.accurate)")
      .def_readwrite("levels", &I2AParams::levels, "pyramid levels above the prefiltered image")
      .def_readwrite("search_radius", &I2AParams::search_radius,
                     "integer search radius at the coarsest level (its px)")
      .def_readwrite("finest_level", &I2AParams::finest_level, "level the iterations stop at")
      .def_readwrite("max_iterations", &I2AParams::max_iterations, "iterations per level")
      .def_readwrite("tolerance", &I2AParams::tolerance, "stop a level below this update (px)")
      .def_readwrite("refine_shift", &I2AParams::refine_shift,
                     "reference shift of the accurate flow field's residual solve (px)")
      .def_readwrite("row_stride", &I2AParams::row_stride,
                     "full-resolution iterations sum every row_stride-th row")
      .def_readwrite("fine_prefilter", &I2AParams::fine_prefilter,
                     "lighter boxcar (px) of translation()'s final iterations (0 = none)")
      .def_static(
          "fields",
          [] {
            py::list out;
            I2AParams::for_each_field([&out](const char* name, auto) { out.append(name); });
            return py::tuple(out);
          },
          "The field names, in order.")
      .def_static("paper", &I2AParams::paper)
      .def_static("accurate", &I2AParams::accurate)
      .def("validate", &I2AParams::validate)
      .def("min_image_size", &I2AParams::min_image_size)
      .def("__repr__", [](const I2AParams& p) {
        std::ostringstream s;
        s << "I2AParams(prefilter=" << p.prefilter << ", patch=" << p.patch << ", shift=" << p.shift
          << ", grid=" << p.grid << ", mode=" << (p.coarse_to_fine() ? "accurate" : "paper") << ")";
        return s.str();
      });

  py::class_<PreparedImage>(m, "PreparedImage",
                            "An image prefiltered once by an I2A (reusable as reference).")
      .def_property_readonly("shape",
                             [](const PreparedImage& p) {
                               return py::make_tuple(p.source_rows, p.source_cols);
                             })
      .def_readonly("prefilter", &PreparedImage::prefilter)
      .def_readonly("fine_prefilter", &PreparedImage::fine_prefilter)
      .def_property_readonly("n_levels", [](const PreparedImage& p) { return p.levels.size(); })
      .def(
          "level",
          [](const PreparedImage& p, int k) {
            if (k < 0 || k >= static_cast<int>(p.levels.size()))
              throw py::value_error("level must be in [0, " + std::to_string(p.levels.size()) +
                                    "), got " + std::to_string(k));
            const ImageF& im = p.levels[k];
            py::array_t<float> out({im.rows, im.cols});
            std::copy(im.data.begin(), im.data.end(), out.mutable_data());
            return out;
          },
          py::arg("k") = 0, "copy of pyramid level k (0 = the boxcar-filtered image)")
      .def(
          "fine",
          [](const PreparedImage& p) -> py::object {
            if (p.fine_prefilter == 0) return py::none();
            const ImageF im = p.fine_image();
            py::array_t<float> out({im.rows, im.cols});
            std::copy(im.data.begin(), im.data.end(), out.mutable_data());
            return std::move(out);
          },
          "copy of the fine_prefilter boxcar image (accurate mode), None without one");

  py::class_<Translation>(m, "Translation")
      .def_readonly("dx", &Translation::dx)
      .def_readonly("dy", &Translation::dy)
      .def_readonly("valid", &Translation::valid)
      .def_readonly("iterations", &Translation::iterations)
      .def("__repr__", [](const Translation& t) {
        std::ostringstream s;
        s << "Translation(dx=" << t.dx << ", dy=" << t.dy << ", valid=" << (t.valid ? "True" : "False")
          << ")";
        return s.str();
      });

  py::class_<Similarity>(m, "Similarity",
                         "Global similarity: centre translation (px), scale change, rotation (rad).")
      .def(py::init([](double dx, double dy, double scale, double rotation) {
             Similarity t;
             t.dx = dx;
             t.dy = dy;
             t.scale = scale;
             t.rotation = rotation;
             t.valid = std::isfinite(dx) && std::isfinite(dy) && std::isfinite(scale) &&
                       std::isfinite(rotation) && scale > -1.0;
             return t;
           }),
           py::arg("dx"), py::arg("dy"), py::arg("scale") = 0.0, py::arg("rotation") = 0.0)
      .def_readonly("dx", &Similarity::dx)
      .def_readonly("dy", &Similarity::dy)
      .def_readonly("scale", &Similarity::scale)
      .def_readonly("rotation", &Similarity::rotation)
      .def_readonly("valid", &Similarity::valid)
      .def("__repr__", [](const Similarity& t) {
        std::ostringstream s;
        s << "Similarity(dx=" << t.dx << ", dy=" << t.dy << ", scale=" << t.scale
          << ", rotation=" << t.rotation << ", valid=" << (t.valid ? "True" : "False") << ")";
        return s.str();
      });

  py::class_<FlowField>(m, "FlowField",
                        "Flow on a grid of patch centres: u (+columns), v (+rows) in px.")
      .def_property_readonly("x", [](const FlowField& f) { return grid_array(f.x, f.grid_rows, f.grid_cols); })
      .def_property_readonly("y", [](const FlowField& f) { return grid_array(f.y, f.grid_rows, f.grid_cols); })
      .def_property_readonly("u", [](const FlowField& f) { return grid_array(f.u, f.grid_rows, f.grid_cols); })
      .def_property_readonly("v", [](const FlowField& f) { return grid_array(f.v, f.grid_rows, f.grid_cols); })
      .def_property_readonly("valid",
                             [](const FlowField& f) {
                               py::array_t<bool> out({f.grid_rows, f.grid_cols});
                               std::copy(f.valid.begin(), f.valid.end(), out.mutable_data());
                               return out;
                             })
      .def_readonly("centre_x", &FlowField::centre_x)
      .def_readonly("centre_y", &FlowField::centre_y)
      .def("count_valid", &FlowField::count_valid);

  py::class_<I2A>(m, "I2ACore")
      .def(py::init<const I2AParams&>(), py::arg("params") = I2AParams::paper())
      .def_property_readonly("params", &I2A::params)
      .def(
          "prepare", [](const I2A& i2a, const py::array& image) { return prepare_array(i2a, image); },
          py::arg("image"))
      .def("translation", &I2A::translation, py::arg("ref"), py::arg("cur"),
           py::arg("guess") = Eigen::Vector2d::Zero(), py::call_guard<py::gil_scoped_release>())
      .def("translation_from", &I2A::translation_from, py::arg("ref"), py::arg("cur"), py::arg("guess"),
           py::arg("start_level"), py::call_guard<py::gil_scoped_release>(),
           "tracking: registered from guess at pyramid level start_level, without the coarse search")
      .def("similarity",
           py::overload_cast<const PreparedImage&, const PreparedImage&, const Similarity&>(
               &I2A::similarity, py::const_),
           py::arg("ref"), py::arg("cur"), py::arg("guess"), py::call_guard<py::gil_scoped_release>())
      .def("similarity",
           py::overload_cast<const PreparedImage&, const PreparedImage&, const Eigen::Vector2d&>(
               &I2A::similarity, py::const_),
           py::arg("ref"), py::arg("cur"), py::arg("guess") = Eigen::Vector2d::Zero(),
           py::call_guard<py::gil_scoped_release>())
      .def("flow_field", &I2A::flow_field, py::arg("ref"), py::arg("cur"), py::arg("dense") = false,
           py::arg("guess") = Eigen::Vector2d::Zero(), py::arg("level") = 0,
           py::call_guard<py::gil_scoped_release>());

  py::class_<LockParams>(m, "LockParams",
                         "Lock check of a snapshot registration (NCC of the registered overlap).")
      .def(py::init<>())
      .def_readwrite("enabled", &LockParams::enabled)
      .def_readwrite("min_correlation", &LockParams::min_correlation,
                     "NCC of the registered overlap at `level` below which a match is suspect")
      .def_readwrite("min_overlap", &LockParams::min_overlap, "fraction of the level's image")
      .def_readwrite("level", &LockParams::level, "pyramid level of the check")
      .def_readwrite("wide_search_radius", &LockParams::wide_search_radius,
                     "coarse search radius (coarsest-level px) of the wide re-acquisition")
      .def("validate", &LockParams::validate);

  py::enum_<LockState>(m, "LockState")
      .value("tracking", LockState::Tracking)
      .value("reacquired", LockState::Reacquired)
      .value("lost", LockState::Lost);

  py::class_<SnapshotMatch>(m, "SnapshotMatch")
      .def_readonly("fit", &SnapshotMatch::fit)
      .def_readonly("correlation", &SnapshotMatch::correlation)
      .def_readonly("state", &SnapshotMatch::state)
      .def_property_readonly("valid", &SnapshotMatch::valid)
      .def("__repr__", [](const SnapshotMatch& t) {
        std::ostringstream s;
        const char* state = t.state == LockState::Tracking ? "tracking"
                            : t.state == LockState::Reacquired ? "reacquired" : "lost";
        s << "SnapshotMatch(dx=" << t.fit.dx << ", dy=" << t.fit.dy << ", correlation=" << t.correlation
          << ", state=" << state << ")";
        return s.str();
      });

  py::class_<SnapshotTracker>(m, "SnapshotTracker")
      .def(py::init<const I2AParams&, const LockParams&, bool>(), py::arg("params"), py::arg("lock"),
           py::arg("similarity"))
      .def("capture", &SnapshotTracker::capture, py::arg("image"))
      .def_property_readonly("captured", &SnapshotTracker::captured)
      .def("match", &SnapshotTracker::match, py::arg("image"), py::arg("scale_hint") = 0.0, py::arg("rotation_hint") = 0.0,
           py::arg("motion") = Eigen::Vector2d::Constant(std::numeric_limits<double>::quiet_NaN()),
           py::call_guard<py::gil_scoped_release>(),
           "motion: content displacement (px) since the frame of the last match (e.g. the frame-to-frame "
           "flow), moves the warm start; NaN = unknown")
      .def_property_readonly("last", [](const SnapshotTracker& t) { return t.last(); }, "a copy of the last match")
      .def_property_readonly("running", &SnapshotTracker::running, "match() is in progress on another thread")
      .def_property_readonly("lock", &SnapshotTracker::lock);

  m.def("registration_correlation",
        [](const PreparedImage& ref, const PreparedImage& cur, const Similarity& fit, int level) {
          double overlap = 0.0;
          const double c = registration_correlation(ref, cur, fit, level, &overlap);
          return py::make_tuple(c, overlap);
        },
        py::arg("ref"), py::arg("cur"), py::arg("fit"), py::arg("level"),
        "(NCC, overlap fraction) of the registered overlap at pyramid `level`");

  m.def("loom", &loom, py::arg("field"), "L = Zdot/Z per frame interval (SPEC eq 9)");
  m.def("scale_change", &scale_change, py::arg("field"),
        "image scale change s = (u_R - u_L) / (2 d) of a snapshot-to-current field");
  m.def("height_ratio", &height_ratio, py::arg("scale_change"),
        "h / h_snap = 1 / (1 + s) for a level pinhole camera");
  m.def("attitude_shift_px", &attitude_shift_px, py::arg("euler"), py::arg("euler_ref"),
        py::arg("focal_px"),
        "content shift (px, +columns, +rows) at the image centre caused by the attitude change "
        "from euler_ref to euler (derotation)");
  m.def("mean_flow", &mean_flow, py::arg("field"), "mean (u, v) of the valid vectors (px); NaN if none");
  m.def("image_to_body", py::overload_cast<const DisplacementArray&, double, double>(&image_to_body), py::arg("px"),
        py::arg("focal_px"), py::arg("height"),
        "n x 2 content displacements (+columns, +rows) px -> n x 2 body (x, y) m of a level camera");
  m.def("image_to_ned", py::overload_cast<const DisplacementArray&, double, double, double>(&image_to_ned),
        py::arg("px"), py::arg("focal_px"), py::arg("height"), py::arg("yaw"),
        "n x 2 content displacements (+columns, +rows) px -> n x 2 (north, east) m at heading yaw");
}

}  // namespace snaphover::bindings
