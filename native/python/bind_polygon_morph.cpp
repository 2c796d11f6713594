#include <pybind11/stl.h>

#include <optional>
#include <vector>

#include "bindings.hpp"
#include "coremorph/errors.hpp"
#include "coremorph/polygon_morph.hpp"
#include "coremorph/silhouette.hpp"

namespace coremorph {
namespace {

py::dict fallback_reasons(const PolygonMorphInfo& i) {
  py::dict reasons;
  for (int k = 0; k < kHarmonicFallbackReasons; ++k)
    reasons[harmonic_fallback_name(HarmonicFallback(k))] = i.harmonic_fallback_reasons[std::size_t(k)];
  return reasons;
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

  m.def("silhouette", [](const DoubleArray& points, const IndexArray& tris, int resolution, double tolerance) {
    std::vector<Vec2> pts = to_vec2(points, "points");
    std::vector<Tri> t = to_triangles(tris, pts.size(), "silhouette");
    std::vector<Vec2> out;
    {
      py::gil_scoped_release release;
      out = silhouette(pts, t, resolution, tolerance);
    }
    return from_vec2(out);
  }, py::arg("points"), py::arg("triangles"), py::kw_only(), py::arg("resolution") = 512, py::arg("tolerance") = 0.5,
     "Largest outer outline (N, 2), counter-clockwise, of the union of 2D triangles.");

  RecordBinder<PolygonMorphInfo>(m, "PolygonMorphInfo", "What the 2D decomposition found.")
      .field("core_components", &PolygonMorphInfo::core_components, "Components of A∩B.")
      .field("absorbed_parts", &PolygonMorphInfo::absorbed_parts, "Parts of A outside the core.")
      .field("grown_parts", &PolygonMorphInfo::grown_parts, "Parts of B outside the core.")
      .field("contained", &PolygonMorphInfo::contained, "One shape contains the other.")
      .field("harmonic_fallbacks", &PolygonMorphInfo::harmonic_fallbacks,
             "Harmonic parts grown by Projection instead (the sum of the reasons).")
      .computed("harmonic_fallback_reasons", &fallback_reasons, "Those fallbacks counted by reason name.")
      .done();

  py::class_<PolygonMorph>(m, "PolygonMorph", "Vertex paths of a 2D growth morph.")
      .def_property_readonly("vertex_count", &PolygonMorph::vertex_count)
      .def_property_readonly("info", &PolygonMorph::info)
      .def("sample", [](const PolygonMorph& pm, const DoubleArray& times, const std::string& interp) {
        return sample_frames(pm, times, interp, 2);
      }, py::arg("times"), py::kw_only(), py::arg("interpolation") = name(kDefaultInterpolation),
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
    std::vector<Vec2> a = to_vec2(source, "source"), b = to_vec2(target, "target");
    py::gil_scoped_release release;
    return morph_polygons(a, b, opt);
  }, py::arg("source"), py::arg("target"), py::kw_only(), py::arg("method") = name(PolygonMorphOptions{}.method),
     py::arg("spacing") = py::none(), py::arg("timing") = name(PolygonMorphOptions{}.harmonic_timing),
     "Growth morph from polygon source (N,2) to polygon target (M,2).");
}

}  // namespace coremorph
