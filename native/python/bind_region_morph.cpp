#include <pybind11/stl.h>

#include <string>
#include <vector>

#include "bindings.hpp"
#include "coremorph/errors.hpp"
#include "coremorph/region_morph.hpp"

namespace coremorph {
namespace {

Region to_region(const std::vector<DoubleArray>& contours, const std::string& which) {
  Region r;
  for (std::size_t c = 0; c < contours.size(); ++c) r.push_back(to_vec2(contours[c], which + " contour " + std::to_string(c)));
  return r;
}

// The fill rules' names, in enum order; FILL_RULES exports them.
constexpr const char* kFillNames[] = {"evenodd", "nonzero"};

const char* fill_name(FillRule rule) { return kFillNames[static_cast<int>(rule)]; }

FillRule parse_fill(const std::string& name, const std::string& which) {
  if (name == kFillNames[0]) return FillRule::EvenOdd;
  if (name == kFillNames[1]) return FillRule::NonZero;
  throw InputError("unknown " + which + " fill rule '" + name + "' (expected one of: evenodd, nonzero)");
}

}  // namespace

void bind_region_morph(py::module_& m) {
  RecordBinder<RegionMorphInfo>(m, "RegionMorphInfo", "What the region decomposition found.")
      .field("core_components", &RegionMorphInfo::core_components, "Edge-connected components of A∩B.")
      .field("absorbed_parts", &RegionMorphInfo::absorbed_parts, "Components of A∖B.")
      .field("grown_parts", &RegionMorphInfo::grown_parts, "Components of B∖A.")
      .field("seeded_parts", &RegionMorphInfo::seeded_parts,
             "Parts that start or end at a seed: islands of one side, holes that close or open.")
      .field("topology_events", &RegionMorphInfo::topology_events,
             "Changes of the shown region's topology: seeds, saddles where fronts meet or split, and what "
             "fronts do at a part's further core contacts (they join the core, and close holes against it).")
      .field("mesh_vertices", &RegionMorphInfo::mesh_vertices, "Vertices of the triangulation of A∪B.")
      .field("mesh_triangles", &RegionMorphInfo::mesh_triangles, "Triangles of the triangulation of A∪B.")
      .field("repairs", &RegionMorphInfo::repairs, "Repairs made to the input, as sentences.")
      .done();

  py::class_<RegionMorph>(m, "RegionMorph", "A 2D region growth: moving vertices, fixed triangles.")
      .def_property_readonly("vertex_count", &RegionMorph::vertex_count)
      .def_property_readonly("info", &RegionMorph::info)
      .def_property_readonly("triangles", [](const RegionMorph& r) {
        const auto& t = r.triangles();
        return py::array_t<std::int32_t>({py::ssize_t(t.size() / 3), py::ssize_t(3)}, t.data());
      }, "(F, 3) int32, counter-clockwise.")
      .def_property_readonly("pieces", [](const RegionMorph& r) {
        const auto& p = r.pieces();
        return py::array_t<std::int8_t>(py::ssize_t(p.size()), reinterpret_cast<const std::int8_t*>(p.data()));
      }, "(F,) int8 per triangle: 0 core, 1 absorbed (of A only), 2 grown (of B only).")
      .def_property_readonly("parts", [](const RegionMorph& r) {
        const auto& p = r.parts();
        return py::array_t<std::int32_t>(py::ssize_t(p.size()), p.data());
      }, "(F,) int32 per triangle: its part, -1 for the core.")
      .def("sample", [](const RegionMorph& r, const DoubleArray& times) {
        if (times.ndim() != 1) throw InputError("times must be a 1-D array");
        const std::size_t n = std::size_t(times.shape(0)), v = r.vertex_count();
        for (std::size_t k = 0; k < n; ++k)
          if (!std::isfinite(times.data()[k])) throw InputError("times must be finite numbers");
        py::array_t<double> out({py::ssize_t(n), py::ssize_t(v), py::ssize_t(2)});
        double* dst = out.mutable_data();
        const double* ts = times.data();
        {
          py::gil_scoped_release release;
          r.sample(ts, n, dst);
        }
        return out;
      }, py::arg("times"), "Vertex positions at the given times: (T, V, 2).");

  m.attr("FILL_RULES") = py::make_tuple(kFillNames[0], kFillNames[1]);
  const RegionMorphOptions defaults;
  m.def("morph_regions", [](const std::vector<DoubleArray>& source, const std::vector<DoubleArray>& target,
                            const std::string& timing, double max_edge, const std::string& source_fill,
                            const std::string& target_fill) {
    RegionMorphOptions opt;
    opt.source_fill = parse_fill(source_fill, "source");
    opt.target_fill = parse_fill(target_fill, "target");
    opt.timing = parse_harmonic_timing(timing);
    opt.max_edge = max_edge;
    Region a = to_region(source, "source"), b = to_region(target, "target");
    py::gil_scoped_release release;
    return morph_regions(a, b, opt);
  }, py::arg("source"), py::arg("target"), py::kw_only(), py::arg("timing") = name(defaults.timing),
     py::arg("max_edge") = defaults.max_edge, py::arg("source_fill") = fill_name(defaults.source_fill),
     py::arg("target_fill") = fill_name(defaults.target_fill),
     "Growth from region source (list of (N,2) contours) to region target, each filled by its rule.");
}

}  // namespace coremorph
