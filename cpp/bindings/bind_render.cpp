// Python bindings of render/: Camera, Ground, Renderer. Types only; the texture search path of
// Ground.default() lives in snaphover/render.py.
#include <cmath>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include <pybind11/eigen.h>
#include <pybind11/numpy.h>
#include <pybind11/stl.h>

#include "bindings/bindings.hpp"
#include "common/check.hpp"
#include "render/camera.hpp"
#include "render/backend.hpp"
#include "render/ground.hpp"
#include "render/rasteriser.hpp"
#include "render/renderer.hpp"

namespace py = pybind11;

namespace snaphover::bindings {

namespace {

constexpr double kDeg = M_PI / 180.0;

std::string dtype_name(const py::array& a) { return py::str(a.dtype()).cast<std::string>(); }

std::string shape_string(const py::array& a) {
  std::string s = "(";
  for (py::ssize_t i = 0; i < a.ndim(); ++i) s += (i ? ", " : "") + std::to_string(a.shape(i));
  return s + (a.ndim() == 1 ? ",)" : ")");
}

bool is_path(const py::handle& object) {
  return py::isinstance<py::str>(object) || py::hasattr(object, "__fspath__");
}

Eigen::Vector3d vector3(const py::handle& object, const char* name) {
  py::array_t<double> a;
  try {
    a = py::array_t<double, py::array::forcecast>::ensure(object);
  } catch (const py::error_already_set&) {
  }
  if (!a || a.ndim() != 1 || a.shape(0) != 3)
    fail(name, " must be 3 numbers, got ", py::repr(object).cast<std::string>());
  return {a.at(0), a.at(1), a.at(2)};
}

std::string backend_name(const py::object& backend) {
  if (backend.is_none()) return "";
  if (!py::isinstance<py::str>(backend))
    fail("backend must be a string (one of 'auto', 'cpu', 'osmesa', 'egl', 'egl-gpu') or None, got ",
         py::repr(backend).cast<std::string>());
  return backend.cast<std::string>();
}

py::dict gl_info_dict(const GlInfo& info) {
  py::dict d;
  d["backend"] = info.backend;
  d["vendor"] = info.vendor;
  d["renderer"] = info.renderer;
  d["version"] = info.version;
  return d;
}

}  // namespace

Texture texture_from_array(const py::handle& object, const char* name) {
  if (!py::isinstance<py::array>(object))
    fail(name, " must be a NumPy uint8 array or a path, got ", py::str(py::type::of(object)).cast<std::string>());
  py::array array = py::reinterpret_borrow<py::array>(object);
  if (array.dtype().kind() != 'u' || array.itemsize() != 1)
    fail(name, " must have dtype uint8, got ", dtype_name(array));
  const bool gray = array.ndim() == 2 || (array.ndim() == 3 && array.shape(2) == 1);
  const bool colour = array.ndim() == 3 && array.shape(2) == 3;
  if (!gray && !colour) fail(name, " must have shape (H, W) or (H, W, 3), got ", shape_string(array));
  if (array.size() == 0) fail(name, " must not be empty, got shape ", shape_string(array));
  auto contiguous = py::array_t<std::uint8_t, py::array::c_style | py::array::forcecast>::ensure(array);
  Texture texture;
  texture.height = int(array.shape(0));
  texture.width = int(array.shape(1));
  texture.channels = colour ? 3 : 1;
  texture.texels.assign(contiguous.data(), contiguous.data() + contiguous.size());
  texture.validate();
  return texture;
}


namespace {

// An image file's texture: decoded in Python (snaphover/_images.py, Pillow), since the core reads
// no files. Its ValueError for a missing or unreadable file reaches the caller unchanged.
Texture texture_from_file(const py::handle& path) {
  return texture_from_array(py::module_::import("snaphover._images").attr("read_texture")(path), "image");
}

}  // namespace

void bind_render(py::module_& m) {
  py::class_<Camera>(m, "Camera", R"doc(
Downward-looking pinhole camera fixed to the body (:ref:`model-camera`).

Optical axis = camera +z (body down for the default mounting), image up = body forward (+x),
image right = body right (+y). A point at camera coordinates (X, Y, Z), Z > 0, lands at
``col = W/2 + f Y/Z``, ``row = H/2 - f X/Z`` with ``f = (W/2)/tan(fov/2)`` (horizontal fov);
pixel (r, c) has its centre at (c + 0.5, r + 0.5).

Parameters
----------
width, height : int, default 400
    Image size in pixels, 1 to 16384 each.
fov : float, default pi/3
    Horizontal field of view in radians, 1 to 150 deg (``Camera.MIN_FOV``, ``Camera.MAX_FOV``;
    default 60 deg), the unit of ``ClosedLoopConfig.camera_fov`` and of the scenario setting
    ``camera_fov``.
mount_offset : (3,) float, default (0, 0, 0)
    Camera centre in body axes, metres.
mount_euler : (3,) float, default (0, 0, 0)
    Camera (roll, pitch, yaw) relative to the body, radians, 3-2-1.

Raises
------
ValueError
    For a size or field of view out of range, or a mounting that is not 3 finite numbers,
    naming the argument.

Examples
--------
>>> import math
>>> import snaphover as sh
>>> camera = sh.Camera(400, 400, math.radians(60))
>>> round(camera.focal_px, 3)
346.41
>>> camera.project([0.1, 0.0, 0.0], position=[0.0, 0.0, -1.0], euler=[0.0, 0.0, 0.0]).round(2)
array([200.  , 165.36])
)doc")
      .def(py::init([](int width, int height, double fov, const py::object& mount_offset,
                       const py::object& mount_euler) {
             return Camera(width, height, fov, vector3(mount_offset, "mount_offset"), vector3(mount_euler, "mount_euler"));
           }),
           py::arg("width") = Camera::kDefaultWidth, py::arg("height") = Camera::kDefaultHeight,
           py::arg("fov") = Camera::kDefaultFov,
           py::arg("mount_offset") = py::make_tuple(0.0, 0.0, 0.0),
           py::arg("mount_euler") = py::make_tuple(0.0, 0.0, 0.0))
      .def_readonly_static("MIN_FOV", &Camera::kMinFov, "The smallest field of view, rad (1 deg).")
      .def_readonly_static("MAX_FOV", &Camera::kMaxFov, "The largest field of view, rad (150 deg).")
      .def_property_readonly("width", &Camera::width, "Image width, px.")
      .def_property_readonly("height", &Camera::height, "Image height, px.")
      .def_property_readonly("shape", [](const Camera& c) { return py::make_tuple(c.height(), c.width()); },
                             "(height, width) of the image, px.")
      .def_property_readonly("fov", &Camera::fov, "Horizontal field of view, rad.")
      .def_property_readonly("fov_deg", [](const Camera& c) { return c.fov() / kDeg; }, "Horizontal field of view, deg.")
      .def_property_readonly("focal_px", &Camera::focal_px, "Focal length in pixels, (W/2)/tan(fov/2).")
      .def_property_readonly("principal_point", [](const Camera& c) { return py::make_tuple(c.cx(), c.cy()); },
                             "(col, row) of the optical axis: (W/2, H/2), px.")
      .def_property_readonly("mount_offset", &Camera::mount_offset_body, "Camera centre in body axes, m (3,).")
      .def_property_readonly("mount_euler", &Camera::mount_euler, "Camera (roll, pitch, yaw) relative to the body, rad (3,).")
      .def(
          "project",
          [](const Camera& camera, const py::object& points_ned, const py::object& position,
             const py::object& euler) {
            auto points = py::array_t<double, py::array::c_style | py::array::forcecast>::ensure(points_ned);
            const bool single = points && points.ndim() == 1 && points.shape(0) == 3;
            if (!points || (!single && (points.ndim() != 2 || points.shape(1) != 3)))
              fail("points_ned must have shape (N, 3) or (3,), got ",
                   points ? shape_string(points) : py::repr(points_ned).cast<std::string>());
            const py::ssize_t n = single ? 1 : points.shape(0);
            Eigen::Matrix<double, Eigen::Dynamic, 3> p(n, 3);
            const double* data = points.data();
            for (py::ssize_t i = 0; i < n; ++i)
              for (int k = 0; k < 3; ++k) p(i, k) = data[3 * i + k];
            Eigen::Matrix<double, Eigen::Dynamic, 2> uv =
                camera.project(p, vector3(position, "position"), vector3(euler, "euler"));
            if (single) return py::cast(Eigen::Vector2d(uv.row(0).transpose()));
            return py::cast(uv);
          },
          py::arg("points_ned"), py::arg("position"), py::arg("euler"),
          R"doc(Continuous image coordinates of world points.

Parameters
----------
points_ned : (N, 3) or (3,) float
    World points, NED, m.
position : (3,) float
    Body position, NED, m.
euler : (3,) float
    Body (roll, pitch, yaw), rad.

Returns
-------
numpy.ndarray
    (N, 2), or (2,) for one point: (col, row) in px; NaN for points on or behind the camera
    plane.

Raises
------
ValueError
    For arrays of the wrong shape or not finite, naming the argument.
)doc")
      .def("__repr__", [](const Camera& c) {
        return "Camera(width=" + std::to_string(c.width()) + ", height=" + std::to_string(c.height()) +
               ", fov=" + py::str("{:.10g}").format(c.fov()).cast<std::string>() + ")  # " +
               py::str("{:.10g}").format(c.fov() / kDeg).cast<std::string>() + " deg";
      });

  py::class_<Ground>(m, "Ground", R"doc(
Textured ground plane z = 0, laid like a map and mirrored into an endless field (:ref:`model-camera`).

Texel (row i, col j) covers north x in [-(i+1) s, -i s] and east y in [j s, (j+1) s] with
s = metres_per_texel: texel (0, 0)'s corner is at the world origin, columns run east, rows run
south. The texture repeats mirrored in x and y (the paper's tiling), so there are no seams.
Build it with :meth:`from_image`, :meth:`from_tiles` or :meth:`default` (there is no other
constructor).

Examples
--------
>>> import numpy as np
>>> import snaphover as sh
>>> sh.Ground.from_image(np.zeros((64, 64), np.uint8), metres_per_texel=0.01).tile_size
(0.64, 0.64)
)doc")
      .def_static(
          "from_image",
          [](const py::object& image, double metres_per_texel) {
            if (is_path(image)) return Ground(texture_from_file(image), metres_per_texel);
            return Ground(texture_from_array(image, "image"), metres_per_texel);
          },
          py::arg("image"), py::arg("metres_per_texel") = Ground::kDefaultMetresPerTexel,
          R"doc(Ground from an image array or file.

Parameters
----------
image : numpy.ndarray or str or os.PathLike
    A uint8 array, (H, W) gray or (H, W, 3) RGB, or the path of an image file in any format
    Pillow reads: gray stays gray, colour becomes RGB with alpha dropped, 16-bit samples keep
    their high byte.
metres_per_texel : float, default 0.002
    Size of one texel on the ground, m (> 0).

Returns
-------
Ground

Raises
------
ValueError
    For an array of another dtype or shape, an empty one, a missing or unreadable file, or a bad
    ``metres_per_texel``.
)doc")
      .def_static(
          "from_tiles",
          [](const py::sequence& tiles, std::pair<int, int> grid, double metres_per_texel) {
            std::vector<Texture> textures;
            for (std::size_t k = 0; k < tiles.size(); ++k)
              textures.push_back(texture_from_array(tiles[k], ("tiles[" + std::to_string(k) + "]").c_str()));
            if (textures.empty()) fail("tiles must not be empty");
            return Ground::from_tiles(textures, grid.first, grid.second, metres_per_texel);
          },
          py::arg("tiles"), py::arg("grid") = std::make_pair(6, 6), py::arg("metres_per_texel") = Ground::kDefaultMetresPerTexel,
          R"doc(Ground from equal tiles laid row-major in a grid (the paper: 6 x 6 tiles of 256 x 256).

Parameters
----------
tiles : sequence of numpy.ndarray
    ``rows * cols`` uint8 arrays of one shape, (h, w) or (h, w, 3).
grid : (int, int), default (6, 6)
    (rows, cols) of tiles.
metres_per_texel : float, default 0.002
    Size of one texel on the ground, m (> 0).

Returns
-------
Ground

Raises
------
ValueError
    For no tiles, a count that does not fill the grid, tiles of different shapes, or a bad
    array (naming ``tiles[k]``).
)doc")
      .def_static(
          "default",
          [](double metres_per_texel) {
            // The shipped grass photograph, in the package's data folder (CC0, data/ATTRIBUTION.md).
            const py::object path =
                py::module_::import("importlib.resources").attr("files")("snaphover").attr("joinpath")("data", "grass.png");
            return Ground(texture_from_file(py::str(path)), metres_per_texel);
          },
          py::arg("metres_per_texel") = Ground::kDefaultMetresPerTexel,
          R"doc(The shipped grass photograph (512 x 512 gray, CC0) as ground.

Parameters
----------
metres_per_texel : float, default 0.002
    Size of one texel on the ground, m (> 0): 2 mm makes a 1.024 m tile.

Returns
-------
Ground
)doc")
      .def_readonly_static("DEFAULT_METRES_PER_TEXEL", &Ground::kDefaultMetresPerTexel,
                           "The default texel size, m (0.002; :ref:`model-camera`).")
      .def_property_readonly("metres_per_texel", &Ground::metres_per_texel, "Size of one texel on the ground, m.")
      .def_property_readonly("tile_size", [](const Ground& g) { return py::make_tuple(g.tile_north(), g.tile_east()); },
                             "(north, east) extent of one texture tile, metres.")
      .def_property_readonly(
          "texture",
          [](const Ground& g) {
            const Texture& t = g.texture();
            std::vector<py::ssize_t> shape = {t.height, t.width};
            if (t.channels == 3) shape.push_back(3);
            return py::array_t<std::uint8_t>(shape, t.texels.data());
          },
          "A copy of the texture, uint8 (H, W) or (H, W, 3).")
      .def("__repr__", [](const Ground& g) {
        const Texture& t = g.texture();
        return "Ground(" + std::to_string(t.height) + " x " + std::to_string(t.width) + " x " +
               std::to_string(t.channels) + " texels, metres_per_texel=" +
               py::repr(py::float_(g.metres_per_texel())).cast<std::string>() + ")";
      });

  m.def("gl_backend_choices", &gl_backend_choices, "Every backend name, a list of str: auto, cpu, osmesa, egl, egl-gpu.");
  m.def("gl_backends_built", &gl_backends_built,
        "The backends compiled into this build, a list of str: cpu, then osmesa and egl where found.");
  m.def("resolve_gl_backend", &resolve_gl_backend, py::arg("backend"), R"doc(The backend name a request means.

Parameters
----------
backend : str
    A name of :data:`~snaphover.render.GL_BACKEND_CHOICES`, or '' for ``$SNAPHOVER_GL``, else 'auto'.

Returns
-------
str

Raises
------
ValueError
    For an unknown name (saying where it came from).
)doc");
  m.def(
      "gl_info",
      [](const std::string& backend) {
        GlInfo info;
        {
          py::gil_scoped_release release;
          info = gl_info(backend);
        }
        return gl_info_dict(info);
      },
      py::arg("backend") = "", R"doc(What a renderer of ``backend`` gets (one small context, made and destroyed).

Parameters
----------
backend : str, default ''
    A backend name, or '' for ``$SNAPHOVER_GL``, else 'auto'.

Returns
-------
dict
    ``{"backend", "vendor", "renderer", "version"}``, str each.

Raises
------
ValueError
    For an unknown name.
RuntimeError
    Naming the library to install when the backend cannot start.
)doc");

  py::class_<Renderer>(m, "Renderer", R"doc(
The camera's view of a Ground (:ref:`model-camera`).

Mipmapped trilinear sampling of the mirrored texture, drawn on the CPU or by OpenGL (llvmpipe
through EGL or OSMesa, or a GPU). Builds the mip pyramid once (the GL backends also make a
context and upload the texture, about 0.1 s): create it once and reuse it. Several renderers
may live in one process, of any backends; each can be used from any thread, one call at a
time. Rendering (and construction) release the GIL. With multiprocessing and a GL backend,
create renderers inside the worker processes: llvmpipe's threads do not survive a fork.

Parameters
----------
camera : snaphover.Camera
    The camera (copied).
ground : snaphover.Ground
    The ground (its texture is copied into the renderer).
backend : str or None, default None
    ``"auto"`` (a hardware EGL device where there is one, else ``"cpu"``), ``"cpu"`` (no
    OpenGL: the ground sampled on the CPU, the same picture within a gray level or two),
    ``"egl"`` (llvmpipe: EGL's software device or surfaceless platform), ``"egl-gpu"`` (the
    first hardware EGL device), ``"osmesa"``; None (or ""): the ``SNAPHOVER_GL`` environment
    variable, else ``"auto"``.
threads : int, default 1
    The cpu backend's threads per frame, 1 to 64 (any count gives the same image; the GL
    backends ignore it).

Raises
------
ValueError
    For another backend name or thread count.
RuntimeError
    Naming the library to install when the backend cannot start.

Examples
--------
>>> import snaphover as sh
>>> renderer = sh.Renderer(sh.Camera(), sh.Ground.default(), backend="auto")
>>> image = renderer.render(position=[0.0, 0.0, -1.0], euler=[0.0, 0.0, 0.0])
>>> image.shape, image.dtype.name
((400, 400), 'uint8')
)doc")
      .def(py::init([](const Camera& camera, const Ground& ground, const py::object& backend, int threads) {
             const std::string name = backend_name(backend);
             py::gil_scoped_release release;
             return std::make_unique<Renderer>(camera, ground, name, threads);
           }),
           py::arg("camera"), py::arg("ground"), py::arg("backend") = py::none(), py::arg("threads") = 1)
      .def_property_readonly("threads", &Renderer::threads, "The cpu backend's threads per frame, 1 to 64.")
      .def(
          "mip_levels",
          [](Renderer& r) {
            std::vector<MipLevel> levels;
            {
              py::gil_scoped_release release;
              levels = r.mip_levels();
            }
            py::list out;
            for (const MipLevel& level : levels) {
              py::array_t<std::uint8_t> a({py::ssize_t(level.height), py::ssize_t(level.width), py::ssize_t(4)});
              std::copy(level.rgba.begin(), level.rgba.end(), a.mutable_data());
              out.append(a);
            }
            return out;
          },
          R"doc(The texture's mip pyramid as this renderer's backend holds it (GL: read back from the driver).

Returns
-------
list of numpy.ndarray
    uint8 (h, w, 4) RGBA levels, the full-size one first.
)doc")
      .def_property_readonly("camera", &Renderer::camera, "The :class:`~snaphover.Camera`.")
      .def_property_readonly("metres_per_texel", &Renderer::metres_per_texel, "The ground's texel size, m.")
      .def("__repr__", [](const Renderer& r) {
        return "Renderer(" + std::to_string(r.camera().width()) + " x " + std::to_string(r.camera().height()) +
               ", backend='" + r.backend() + "')";
      })
      .def_property_readonly("backend", &Renderer::backend, "The backend in use: 'cpu', 'osmesa', 'egl' or 'egl-gpu'.")
      .def_property_readonly("gl_info", [](const Renderer& r) { return gl_info_dict(r.gl_info()); },
                             "This renderer's context: a dict of str, backend, vendor, renderer and version.")
      .def_property_readonly("shape", [](const Renderer& r) {
        return py::make_tuple(r.camera().height(), r.camera().width());
      }, "(height, width) of the images, px.")
      .def(
          "render",
          [](Renderer& renderer, const py::object& position, const py::object& euler, py::object out, bool rgb) {
            const Eigen::Vector3d p = vector3(position, "position");
            const Eigen::Vector3d e = vector3(euler, "euler");
            const py::ssize_t h = renderer.camera().height(), w = renderer.camera().width();
            std::vector<py::ssize_t> shape = {h, w};
            if (rgb) shape.push_back(3);
            py::array_t<std::uint8_t> target;
            if (out.is_none()) {
              target = py::array_t<std::uint8_t>(shape);
            } else {
              if (!py::isinstance<py::array>(out))
                fail("out must be a NumPy uint8 array, got ", py::str(py::type::of(out)).cast<std::string>());
              py::array a = py::reinterpret_borrow<py::array>(out);
              if (a.dtype().kind() != 'u' || a.itemsize() != 1) fail("out must have dtype uint8, got ", dtype_name(a));
              bool shape_ok = a.ndim() == py::ssize_t(shape.size());
              for (std::size_t k = 0; shape_ok && k < shape.size(); ++k) shape_ok = a.shape(k) == shape[k];
              if (!shape_ok)
                fail("out must have shape (", h, ", ", w, rgb ? ", 3" : "", "), got ", shape_string(a));
              if (!(a.flags() & py::array::c_style)) fail("out must be C-contiguous");
              if (!a.writeable()) fail("out must be writeable");
              target = py::reinterpret_borrow<py::array_t<std::uint8_t>>(a);
            }
            std::uint8_t* data = target.mutable_data();
            {
              py::gil_scoped_release release;
              if (rgb)
                renderer.render_rgb(p, e, data);
              else
                renderer.render(p, e, data);
            }
            return target;
          },
          py::arg("position"), py::arg("euler"), py::arg("out") = py::none(), py::arg("rgb") = false,
          R"doc(Render the view from a body pose.

Row 0 is the top of the image (body forward). Pixels that see no ground (above the horizon)
are 0. The GIL is released while drawing.

Parameters
----------
position : (3,) float
    Body position, NED, m; the camera must be above the ground (z < 0).
euler : (3,) float
    Body (roll, pitch, yaw), rad.
out : numpy.ndarray, optional
    An array to fill and return instead of a new one: uint8, C-contiguous, writeable, of the
    result's shape.
rgb : bool, default False
    Return the 24-bit RGB render instead of the intensity.

Returns
-------
numpy.ndarray
    uint8 (H, W) intensity, gray = (R + G + B + 1) // 3 (the channel average rounded to
    nearest) of the 24-bit render, or (H, W, 3) RGB with ``rgb=True``.

Raises
------
ValueError
    For a pose that is not 3 finite numbers each, a camera not above the ground, or a bad
    ``out``.
)doc");
}

}  // namespace snaphover::bindings
