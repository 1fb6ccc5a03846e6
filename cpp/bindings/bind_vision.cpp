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
  py::enum_<I2AMode>(m, "I2AMode", R"doc(Which registration an I2A runs (:ref:`model-i2a`).

``paper``: the paper's single step (biased on large shifts); ``accurate``: coarse-to-fine
iterative registration on an image pyramid.
)doc")
      .value("paper", I2AMode::Paper)
      .value("accurate", I2AMode::Accurate);

  py::class_<I2AParams>(m, "I2AParams", R"doc(Settings of Srinivasan's Image Interpolation Algorithm (:ref:`model-i2a`).

``I2AParams()`` (and :meth:`paper`) are the paper's snapshot settings, single step;
:meth:`accurate` adds the coarse-to-fine registration. Sizes are in pixels of the source
image. :meth:`validate` raises ValueError naming a bad field; ``snaphover.I2A`` takes these
fields by name.
)doc")
      .def(py::init<>())
      .def_readwrite("prefilter", &I2AParams::prefilter,
                     "Width N of the N x N boxcar prefilter, px, 1 to 16384 (1: none); default 32.")
      .def_readwrite("patch", &I2AParams::patch,
                     "Width P of the P x P box window of the per-pixel solve, px, 1 to 16384; default 128.")
      .def_readwrite("shift", &I2AParams::shift, "Reference shift D of the per-pixel solve, px, 1 to 16384; default 32.")
      .def_readwrite("grid", &I2AParams::grid,
                     "The flow field is sampled on a grid x grid of patch centres, 1 to 16384; default 16.")
      .def_readwrite("min_gradient", &I2AParams::min_gradient,
                     "Validity of a solve: the least rms gradient of its weaker eigen-direction, intensity/px, >= 0; "
                     "default 1e-4.")
      .def_readwrite("min_eigen_ratio", &I2AParams::min_eigen_ratio,
                     "Validity of a solve: the least ratio smaller / larger eigenvalue of the gradient matrix, in "
                     "[0, 1); default 1e-3.")
      .def_readwrite("mode", &I2AParams::mode,
                     "An :class:`~snaphover.I2AMode`: paper (single step, the default) or accurate (coarse to fine).")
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
      .def_readwrite("levels", &I2AParams::levels,
                     "Accurate mode: pyramid levels above the prefiltered image (each halves the size), 0 to 10; "
                     "default 4.")
      .def_readwrite("search_radius", &I2AParams::search_radius,
                     "Accurate mode: exhaustive integer search radius at the coarsest level, px of that level, 0 to "
                     "256; default 5.")
      .def_readwrite("finest_level", &I2AParams::finest_level,
                     "Accurate mode: the level the iterations stop at, 0 (full resolution, the default) to levels.")
      .def_readwrite("max_iterations", &I2AParams::max_iterations,
                     "Accurate mode: Gauss-Newton iterations per level, 1 to 1000; default 8.")
      .def_readwrite("tolerance", &I2AParams::tolerance,
                     "Accurate mode: a level stops below this update, source px, > 0; default 0.02.")
      .def_readwrite("refine_shift", &I2AParams::refine_shift,
                     "Accurate mode: reference shift of the flow field's residual solve, px, 1 to 16384; default 2.")
      .def_readwrite("row_stride", &I2AParams::row_stride,
                     "Accurate mode: full-resolution iterations sum every row_stride-th row, 1 to 16384; default 1 "
                     "(accurate(): 4).")
      .def_readwrite("fine_prefilter", &I2AParams::fine_prefilter,
                     "Accurate mode: width of the lighter boxcar of translation()'s final iterations, px, 0 (none, "
                     "the default; accurate(): 8) to prefilter.")
      .def_static(
          "fields",
          [] {
            py::list out;
            I2AParams::for_each_field([&out](const char* name, auto) { out.append(name); });
            return py::tuple(out);
          },
          "The field names, in order (a tuple of str).")
      .def_static("paper", &I2AParams::paper,
                  "The paper's snapshot settings: 32 px prefilter, 128 px patch, D = 32 px, 16 x 16 grid, single step.")
      .def_static("accurate", &I2AParams::accurate,
                  "The paper's prefilter and grid with coarse-to-fine registration (row_stride 4, fine_prefilter 8).")
      .def("validate", &I2AParams::validate, R"doc(Check every field.

Raises
------
ValueError
    Naming the bad field.
)doc")
      .def("min_image_size", &I2AParams::min_image_size,
           "The smallest image side these settings accept, px: prefilter - 1 + 2 D + patch (D: shift, or "
           "refine_shift in accurate mode).")
      .def("__repr__", [](const I2AParams& p) {
        std::ostringstream s;
        s << "I2AParams(prefilter=" << p.prefilter << ", patch=" << p.patch << ", shift=" << p.shift
          << ", grid=" << p.grid << ", mode=" << (p.coarse_to_fine() ? "accurate" : "paper") << ")";
        return s.str();
      });

  py::class_<PreparedImage>(m, "PreparedImage", R"doc(An image prefiltered once by an I2A, reusable as reference and as current image.

Made by ``snaphover.I2A.prepare``. Level 0 is the boxcar-filtered image, (rows - N + 1) x
(cols - N + 1) for a prefilter N, its pixel (i, j) the mean of source rows i..i+N-1 and
columns j..j+N-1; level k averages 2 x 2 blocks of level k - 1 (accurate mode).
)doc")
      .def_property_readonly("shape",
                             [](const PreparedImage& p) {
                               return py::make_tuple(p.source_rows, p.source_cols);
                             }, "(rows, cols) of the source image, px.")
      .def_readonly("prefilter", &PreparedImage::prefilter, "The boxcar width it was prepared with, px.")
      .def_readonly("fine_prefilter", &PreparedImage::fine_prefilter, "The fine boxcar width, px (0: none).")
      .def_property_readonly("n_levels", [](const PreparedImage& p) { return p.levels.size(); },
                             "Number of pyramid levels held, level 0 included.")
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
          py::arg("k") = 0, R"doc(A copy of pyramid level ``k``.

Parameters
----------
k : int, default 0
    The level, 0 (the boxcar-filtered image) to ``n_levels - 1``.

Returns
-------
numpy.ndarray
    float32 (rows, cols), intensity.

Raises
------
ValueError
    For a level out of range.
)doc")
      .def(
          "fine",
          [](const PreparedImage& p) -> py::object {
            if (p.fine_prefilter == 0) return py::none();
            const ImageF im = p.fine_image();
            py::array_t<float> out({im.rows, im.cols});
            std::copy(im.data.begin(), im.data.end(), out.mutable_data());
            return std::move(out);
          },
          "A copy of the fine_prefilter boxcar image (accurate mode), float32 (rows, cols); None without one.");

  py::class_<Translation>(m, "Translation", R"doc(The core's registration result; ``snaphover.I2A.translation`` returns :class:`snaphover.Translation`.)doc")
      .def_readonly("dx", &Translation::dx, "Content displacement, +columns, px (NaN if invalid).")
      .def_readonly("dy", &Translation::dy, "Content displacement, +rows, px (NaN if invalid).")
      .def_readonly("valid", &Translation::valid, "False for a textureless pair or no overlap.")
      .def_readonly("iterations", &Translation::iterations, "Gauss-Newton iterations summed over the levels (0 in paper mode).")
      .def("__repr__", [](const Translation& t) {
        std::ostringstream s;
        s << "Translation(dx=" << t.dx << ", dy=" << t.dy << ", valid=" << (t.valid ? "True" : "False")
          << ")";
        return s.str();
      });

  py::class_<Similarity>(m, "Similarity", R"doc(A global similarity between two images (:ref:`model-snapshot`).

Content at image point x of the reference appears at c + t + (1 + scale) R(rotation) (x - c)
in the current image, c the image centre. ``snaphover.I2A.similarity`` returns one; a
translation alone is ``Similarity(dx, dy)``.

Parameters
----------
dx, dy : float
    Translation t of the image centre, +columns and +rows, px.
scale : float, default 0
    Scale change s, magnification - 1 (> -1; > 0: the current image is closer).
rotation : float, default 0
    Rotation, rad, from +columns towards +rows (clockwise on screen).
)doc")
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
      .def_readonly("dx", &Similarity::dx, "Translation of the image centre, +columns, px.")
      .def_readonly("dy", &Similarity::dy, "Translation of the image centre, +rows, px.")
      .def_readonly("scale", &Similarity::scale, "Scale change s, magnification - 1; -scale is the loom of a frame pair.")
      .def_readonly("rotation", &Similarity::rotation, "Rotation, rad, from +columns towards +rows.")
      .def_readonly("valid", &Similarity::valid, "Whether the fit succeeded (finite, scale > -1).")
      .def("__repr__", [](const Similarity& t) {
        std::ostringstream s;
        s << "Similarity(dx=" << t.dx << ", dy=" << t.dy << ", scale=" << t.scale
          << ", rotation=" << t.rotation << ", valid=" << (t.valid ? "True" : "False") << ")";
        return s.str();
      });

  py::class_<FlowField>(m, "FlowField", R"doc(Optic flow sampled on a grid of patch centres (or dense: every patch position).

Made by ``snaphover.I2A.flow_field``. Every array is (grid_rows, grid_cols); positions are
source image coordinates, pixel (r, c) centred at (c + 0.5, r + 0.5).
)doc")
      .def_property_readonly("x", [](const FlowField& f) { return grid_array(f.x, f.grid_rows, f.grid_cols); },
                             "Patch centres, column coordinate, px.")
      .def_property_readonly("y", [](const FlowField& f) { return grid_array(f.y, f.grid_rows, f.grid_cols); },
                             "Patch centres, row coordinate, px.")
      .def_property_readonly("u", [](const FlowField& f) { return grid_array(f.u, f.grid_rows, f.grid_cols); },
                             "Content displacement, +columns, px; NaN where invalid.")
      .def_property_readonly("v", [](const FlowField& f) { return grid_array(f.v, f.grid_rows, f.grid_cols); },
                             "Content displacement, +rows, px; NaN where invalid.")
      .def_property_readonly("valid",
                             [](const FlowField& f) {
                               py::array_t<bool> out({f.grid_rows, f.grid_cols});
                               std::copy(f.valid.begin(), f.valid.end(), out.mutable_data());
                               return out;
                             }, "Whether each vector passed the validity test (bool).")
      .def_readonly("centre_x", &FlowField::centre_x, "Image centre, column coordinate, px.")
      .def_readonly("centre_y", &FlowField::centre_y, "Image centre, row coordinate, px.")
      .def("count_valid", &FlowField::count_valid, "The number of valid vectors.");

  py::class_<I2A>(m, "I2ACore", R"doc(The C++ I2A engine (:ref:`model-i2a`); ``snaphover.I2A`` wraps it with checks.

Displacements are of image content from ``ref`` to ``cur``: +columns, +rows, px. The
registrations release the GIL.

Parameters
----------
params : I2AParams, default I2AParams.paper()
    Valid settings.

Raises
------
ValueError
    For bad settings, naming the field.
)doc")
      .def(py::init<const I2AParams&>(), py::arg("params") = I2AParams::paper())
      .def_property_readonly("params", &I2A::params, "The settings, an :class:`~snaphover.I2AParams`.")
      .def(
          "prepare", [](const I2A& i2a, const py::array& image) { return prepare_array(i2a, image); },
          py::arg("image"), R"doc(Prefilter an image once.

Parameters
----------
image : numpy.ndarray
    2-D uint8 or floating-point (float64 is converted to float32), (rows, cols).

Returns
-------
PreparedImage

Raises
------
ValueError
    For another number of dimensions or dtype.
)doc")
      .def("translation", &I2A::translation, py::arg("ref"), py::arg("cur"),
           py::arg("guess") = Eigen::Vector2d::Zero(), py::call_guard<py::gil_scoped_release>(),
           "Mean content displacement from ``ref`` to ``cur`` (Translation; NaN and valid False for a textureless "
           "pair); ``guess`` (px) centres the coarse search (accurate mode).")
      .def("translation_from", &I2A::translation_from, py::arg("ref"), py::arg("cur"), py::arg("guess"),
           py::arg("start_level"), py::call_guard<py::gil_scoped_release>(),
           "Tracking: registered from ``guess`` (px) at pyramid level ``start_level``, without the coarse search.")
      .def("similarity",
           py::overload_cast<const PreparedImage&, const PreparedImage&, const Similarity&>(
               &I2A::similarity, py::const_),
           py::arg("ref"), py::arg("cur"), py::arg("guess"), py::call_guard<py::gil_scoped_release>(),
           "Global similarity started from a previous pair's Similarity (tracking; an invalid one is a cold start).")
      .def("similarity",
           py::overload_cast<const PreparedImage&, const PreparedImage&, const Eigen::Vector2d&>(
               &I2A::similarity, py::const_),
           py::arg("ref"), py::arg("cur"), py::arg("guess") = Eigen::Vector2d::Zero(),
           py::call_guard<py::gil_scoped_release>(), "Global similarity started from the translation ``guess`` (px).")
      .def("flow_field", &I2A::flow_field, py::arg("ref"), py::arg("cur"), py::arg("dense") = false,
           py::arg("guess") = Eigen::Vector2d::Zero(), py::arg("level") = 0,
           py::call_guard<py::gil_scoped_release>(),
           "The FlowField on the grid (``dense``: every patch position), from ``guess`` (px), computed at pyramid "
           "``level`` (accurate mode; vectors in source px).");

  py::class_<LockParams>(m, "LockParams", R"doc(The lock check of a snapshot registration (:ref:`model-snapshot`).

A match is trusted when the normalised cross-correlation (NCC) of its registered overlap at
pyramid ``level`` reaches ``min_correlation`` and the overlap covers at least
``min_overlap`` of that level's image; a suspect match is re-registered from zero, then with
a wide search. :meth:`validate` raises ValueError naming a bad field.
)doc")
      .def(py::init<>())
      .def_readwrite("enabled", &LockParams::enabled, "Check every match (default True); False trusts every match.")
      .def_readwrite("min_correlation", &LockParams::min_correlation,
                     "NCC of the registered overlap below which a match is suspect, in (-1, 1); default 0.8.")
      .def_readwrite("min_overlap", &LockParams::min_overlap,
                     "The least overlap, a fraction of the level's image, in (0, 1]; default 0.2.")
      .def_readwrite("level", &LockParams::level, "Pyramid level of the check, 0 to 10; default 3.")
      .def_readwrite("wide_search_radius", &LockParams::wide_search_radius,
                     "Coarse search radius of the wide re-acquisition, px of the coarsest level, >= 1; default 12.")
      .def("validate", &LockParams::validate, R"doc(Check every field.

Raises
------
ValueError
    Naming the bad field (``lock.<field>``).
)doc");

  py::enum_<LockState>(m, "LockState", R"doc(How a snapshot match passed the lock check.

``tracking``: the warm-started match passed; ``reacquired``: a registration from zero (or the
wide search) did; ``lost``: nothing passed (the match is NaN).
)doc")
      .value("tracking", LockState::Tracking)
      .value("reacquired", LockState::Reacquired)
      .value("lost", LockState::Lost);

  py::class_<SnapshotMatch>(m, "SnapshotMatch", R"doc(One registration against the snapshot and its lock check (read-only).

``snaphover.Snapshot.last_match`` returns the last one.
)doc")
      .def_readonly("fit", &SnapshotMatch::fit,
                    "The registration, a :class:`~snaphover.Similarity` (dx, dy in px; NaN when lost).")
      .def_readonly("correlation", &SnapshotMatch::correlation, "NCC of the registered overlap, in [-1, 1] (NaN: none).")
      .def_readonly("state", &SnapshotMatch::state, "The :class:`~snaphover.LockState`.")
      .def_property_readonly("valid", &SnapshotMatch::valid, "Whether the match passed (state is not lost).")
      .def("__repr__", [](const SnapshotMatch& t) {
        std::ostringstream s;
        const char* state = t.state == LockState::Tracking ? "tracking"
                            : t.state == LockState::Reacquired ? "reacquired" : "lost";
        s << "SnapshotMatch(dx=" << t.fit.dx << ", dy=" << t.fit.dy << ", correlation=" << t.correlation
          << ", state=" << state << ")";
        return s.str();
      });

  py::class_<SnapshotTracker>(m, "SnapshotTracker", R"doc(Registration against a stored snapshot that knows when it is lost (:ref:`model-snapshot`).

The engine of ``snaphover.Snapshot`` and of the closed loop. Each match warm-starts from the
last trusted one and is checked by :class:`~snaphover.vision.LockParams`. One call at a time: a call from
another thread while :meth:`match` runs raises RuntimeError.

Parameters
----------
params : I2AParams
    The registration's settings (accurate mode for the warm start to mean anything).
lock : LockParams
    The lock check.
similarity : bool
    Register a global similarity instead of a translation.
)doc")
      .def(py::init<const I2AParams&, const LockParams&, bool>(), py::arg("params"), py::arg("lock"),
           py::arg("similarity"))
      .def("capture", &SnapshotTracker::capture, py::arg("image"),
           "Store the PreparedImage ``image`` as the snapshot; forgets the last match.")
      .def_property_readonly("captured", &SnapshotTracker::captured, "Whether a snapshot is stored.")
      .def("match", &SnapshotTracker::match, py::arg("image"), py::arg("scale_hint") = 0.0, py::arg("rotation_hint") = 0.0,
           py::arg("motion") = Eigen::Vector2d::Constant(std::numeric_limits<double>::quiet_NaN()),
           py::call_guard<py::gil_scoped_release>(), R"doc(Register ``image`` against the snapshot (the GIL released).

Parameters
----------
image : PreparedImage
scale_hint, rotation_hint : float, default 0
    Translation mode: the image scale change (> -1) and rotation (rad) the check assumes.
motion : (2,) float, default (nan, nan)
    Content displacement (px) since the frame of the last match (e.g. the frame-to-frame
    flow); moves the warm start. NaN: unknown.

Returns
-------
SnapshotMatch

Raises
------
RuntimeError
    Before the first capture.
)doc")
      .def_property_readonly("last", [](const SnapshotTracker& t) { return t.last(); }, "A copy of the last SnapshotMatch.")
      .def_property_readonly("running", &SnapshotTracker::running, "True while match() is in progress on another thread.")
      .def_property_readonly("lock", &SnapshotTracker::lock, "The LockParams.");

  m.def("registration_correlation",
        [](const PreparedImage& ref, const PreparedImage& cur, const Similarity& fit, int level) {
          double overlap = 0.0;
          const double c = registration_correlation(ref, cur, fit, level, &overlap);
          return py::make_tuple(c, overlap);
        },
        py::arg("ref"), py::arg("cur"), py::arg("fit"), py::arg("level"),
        R"doc(The lock check's numbers for one registration.

Parameters
----------
ref, cur : PreparedImage
fit : Similarity
    ``cur`` mapped by this (a translation is ``Similarity(dx, dy)``).
level : int
    Pyramid level of the check.

Returns
-------
tuple of float
    (NCC, overlap as a fraction of the level's image); NaN if the overlap is empty or
    textureless.
)doc");

  m.def("loom", &loom, py::arg("field"),
        "Loom L = Zdot/Z per frame interval of a frame-to-frame FlowField (:ref:`model-loom`); NaN if no mirror "
        "pair is valid.");
  m.def("scale_change", &scale_change, py::arg("field"),
        "Image scale change s = (u_R - u_L) / (2 d) of a snapshot-to-current FlowField (= -loom).");
  m.def("height_ratio", &height_ratio, py::arg("scale_change"),
        "h / h_snap = 1 / (1 + s) for a level pinhole camera (s > -1).");
  m.def("attitude_shift_px", &attitude_shift_px, py::arg("euler"), py::arg("euler_ref"),
        py::arg("focal_px"),
        "Content shift (px, +columns, +rows) at the image centre caused by the attitude change from ``euler_ref`` "
        "to ``euler`` (rad each), focal length ``focal_px`` (px): the derotation.");
  m.def("mean_flow", &mean_flow, py::arg("field"), "Mean (u, v) of the valid vectors of a FlowField, px (2,); NaN if none.");
  m.def("image_to_body", py::overload_cast<const DisplacementArray&, double, double>(&image_to_body), py::arg("px"),
        py::arg("focal_px"), py::arg("height"),
        "(n, 2) content displacements (+columns, +rows, px) -> (n, 2) body (x, y) translations, m, of a level camera "
        "at ``height`` (m) with focal length ``focal_px`` (px).");
  m.def("image_to_ned", py::overload_cast<const DisplacementArray&, double, double, double>(&image_to_ned),
        py::arg("px"), py::arg("focal_px"), py::arg("height"), py::arg("yaw"),
        "(n, 2) content displacements (+columns, +rows, px) -> (n, 2) (north, east) translations, m, at heading "
        "``yaw`` (rad).");
}

}  // namespace snaphover::bindings
