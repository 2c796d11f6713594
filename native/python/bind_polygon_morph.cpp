#include <pybind11/stl.h>

#include <optional>
#include <vector>

#include "bindings.hpp"
#include "coremorph/errors.hpp"
#include "coremorph/polygon_morph.hpp"
#include "coremorph/silhouette.hpp"

namespace coremorph {

void check_shape(const DoubleArray& a, py::ssize_t cols, const std::string& what) {
  if (a.ndim() != 2 || a.shape(1) != cols)
    throw InputError(what + " must be an (N, " + std::to_string(cols) + ") array of coordinates");
}

namespace {

std::vector<Vec2> to_points(const DoubleArray& a, const std::string& what) {
  check_shape(a, 2, what);
  std::vector<Vec2> pts(std::size_t(a.shape(0)));
  auto r = a.unchecked<2>();
  for (py::ssize_t i = 0; i < a.shape(0); ++i) pts[std::size_t(i)] = {r(i, 0), r(i, 1)};
  return pts;
}

}  // namespace

void bind_polygon_morph(py::module_& m) {
  // The options' names and defaults, owned here and read by the API, the CLI and Blender.
  m.attr("GROWTH_METHODS_2D") = py::tuple(py::cast(std::vector<std::string>(std::begin(kGrowthMethodNames), std::end(kGrowthMethodNames))));
  m.attr("HARMONIC_TIMINGS") = py::tuple(py::cast(std::vector<std::string>(std::begin(kHarmonicTimingNames), std::end(kHarmonicTimingNames))));
  m.attr("INTERPOLATIONS") = py::tuple(py::cast(std::vector<std::string>(std::begin(kInterpolationNames), std::end(kInterpolationNames))));
  m.attr("DEFAULT_METHOD_2D") = name(PolygonMorphOptions{}.method);
  m.attr("DEFAULT_TIMING") = name(PolygonMorphOptions{}.harmonic_timing);
  m.attr("DEFAULT_INTERPOLATION") = name(kDefaultInterpolation);

  m.def("silhouette", [](const DoubleArray& points, const py::array_t<std::int64_t, py::array::c_style | py::array::forcecast>& tris,
                         int resolution, double tolerance) {
    std::vector<Vec2> pts = to_points(points, "points");
    if (tris.ndim() != 2 || tris.shape(1) != 3) throw InputError("triangles must be an (F, 3) array of point indices");
    std::vector<std::array<int, 3>> t(std::size_t(tris.shape(0)));
    auto r = tris.unchecked<2>();
    for (py::ssize_t i = 0; i < tris.shape(0); ++i)
      for (int k = 0; k < 3; ++k) {
        std::int64_t v = r(i, k);
        t[std::size_t(i)][k] = v < 0 || v > INT32_MAX ? -1 : int(v);
      }
    std::vector<Vec2> out;
    {
      py::gil_scoped_release release;
      out = silhouette(pts, t, resolution, tolerance);
    }
    py::array_t<double> a({py::ssize_t(out.size()), py::ssize_t(2)});
    auto w = a.mutable_unchecked<2>();
    for (std::size_t i = 0; i < out.size(); ++i) w(py::ssize_t(i), 0) = out[i].x, w(py::ssize_t(i), 1) = out[i].y;
    return a;
  }, py::arg("points"), py::arg("triangles"), py::arg("resolution") = 512, py::arg("tolerance") = 0.5,
     "Largest outer outline (N, 2), counter-clockwise, of the union of 2D triangles.");

  py::class_<PolygonMorph>(m, "PolygonMorph", "Vertex paths of a 2D growth morph.")
      .def_property_readonly("vertex_count", &PolygonMorph::vertex_count)
      .def_property_readonly("info", [](const PolygonMorph& pm) {
        const auto& i = pm.info();
        py::dict d;
        d["core_components"] = i.core_components;
        d["absorbed_parts"] = i.absorbed_parts;
        d["grown_parts"] = i.grown_parts;
        d["contained"] = i.contained;
        d["harmonic_fallbacks"] = i.harmonic_fallbacks;
        py::dict reasons;
        for (int k = 0; k < kHarmonicFallbackReasons; ++k)
          reasons[harmonic_fallback_name(HarmonicFallback(k))] = i.harmonic_fallback_reasons[std::size_t(k)];
        d["harmonic_fallback_reasons"] = reasons;
        return d;
      })
      .def("sample", [](const PolygonMorph& pm, const DoubleArray& times, const std::string& interp) {
        if (times.ndim() != 1) throw InputError("times must be a 1-D array");
        Interpolation mode = parse_interpolation(interp);
        for (py::ssize_t k = 0; k < times.shape(0); ++k)
          if (!std::isfinite(times.at(k))) throw InputError("times must be finite");
        const py::ssize_t T = times.shape(0), K = py::ssize_t(pm.vertex_count());
        py::array_t<double> out({T, K, py::ssize_t(2)});
        const double* ts = times.data();
        double* o = out.mutable_data();
        {
          py::gil_scoped_release release;
          pm.sample(ts, std::size_t(T), mode, o);
        }
        return out;
      }, py::arg("times"), py::arg("interpolation") = name(kDefaultInterpolation),
         "Frames at the given times: (T, K, 2).")
      .def("paths", [](const PolygonMorph& pm) {
        std::vector<std::int64_t> offsets;
        std::vector<double> points;
        {
          py::gil_scoped_release release;
          pm.paths(offsets, points);
        }
        py::array_t<std::int64_t> off(py::ssize_t(offsets.size()), offsets.data());
        py::array_t<double> pts({py::ssize_t(points.size() / 2), py::ssize_t(2)}, points.data());
        return py::make_tuple(off, pts);
      }, "Vertex paths in CSR form: (offsets (K+1,), points (P, 2)).");

  m.def("morph_polygons", [](const DoubleArray& source, const DoubleArray& target,
                             const std::string& method, std::optional<double> spacing, const std::string& timing) {
    PolygonMorphOptions opt;
    opt.method = parse_growth_method(method);
    opt.harmonic_timing = parse_harmonic_timing(timing);
    opt.spacing = spacing.value_or(0.0);
    if (spacing && !(*spacing > 0)) throw InputError("spacing must be a positive number");
    std::vector<Vec2> a = to_points(source, "source"), b = to_points(target, "target");
    py::gil_scoped_release release;
    return morph_polygons(a, b, opt);
  }, py::arg("source"), py::arg("target"), py::arg("method") = name(PolygonMorphOptions{}.method),
     py::arg("spacing") = py::none(), py::arg("timing") = name(PolygonMorphOptions{}.harmonic_timing),
     "Growth morph from polygon source (N,2) to polygon target (M,2).");
}

}  // namespace coremorph
