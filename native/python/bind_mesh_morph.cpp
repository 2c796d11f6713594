#include <pybind11/functional.h>
#include <pybind11/stl.h>

#include <cstring>
#include <optional>

#include "bindings.hpp"
#include "coremorph/errors.hpp"
#include "coremorph/mesh_io.hpp"
#include "coremorph/mesh_morph.hpp"
#include "coremorph/mesh_queries.hpp"
#include "coremorph/testing.hpp"

namespace coremorph {
namespace {

using IndexArray = py::array_t<std::int64_t, py::array::c_style | py::array::forcecast>;

TriangleMesh to_mesh(const py::tuple& vf, const std::string& what) {
  if (vf.size() != 2) throw InputError(what + " must be a (vertices, triangles) pair");
  DoubleArray V;
  IndexArray F;
  try {
    V = vf[0].cast<DoubleArray>();
    F = vf[1].cast<IndexArray>();
  } catch (const py::cast_error&) {
    throw InputError(what + " must be a pair of numeric arrays: vertices (V,3), triangles (F,3)");
  }
  check_shape(V, 3, what + " vertices");
  if (F.ndim() != 2 || F.shape(1) != 3) throw InputError(what + " triangles must be an (F, 3) array of vertex indices");
  TriangleMesh m;
  auto v = V.unchecked<2>();
  for (py::ssize_t i = 0; i < V.shape(0); ++i) m.vertices.push_back({v(i, 0), v(i, 1), v(i, 2)});
  auto f = F.unchecked<2>();
  for (py::ssize_t i = 0; i < F.shape(0); ++i) {
    Tri t;
    for (int k = 0; k < 3; ++k) {
      std::int64_t idx = f(i, k);
      if (idx < 0 || idx >= V.shape(0))
        throw InputError(what + ": triangle " + std::to_string(i) + " refers to vertex " + std::to_string(idx) +
                         ", but there are " + std::to_string(V.shape(0)) + " vertices");
      t[k] = int(idx);
    }
    m.faces.push_back(t);
  }
  return m;
}

std::vector<Vec3> to_points3(const DoubleArray& queries) {
  check_shape(queries, 3, "queries");
  std::vector<Vec3> q(std::size_t(queries.shape(0)));
  auto r = queries.unchecked<2>();
  for (py::ssize_t i = 0; i < queries.shape(0); ++i) q[std::size_t(i)] = {r(i, 0), r(i, 1), r(i, 2)};
  return q;
}

py::array_t<std::int32_t> faces_array(const std::vector<Tri>& faces) {
  py::array_t<std::int32_t> out({py::ssize_t(faces.size()), py::ssize_t(3)});
  auto o = out.mutable_unchecked<2>();
  for (std::size_t i = 0; i < faces.size(); ++i)
    for (int k = 0; k < 3; ++k) o(py::ssize_t(i), k) = faces[i][k];
  return out;
}

}  // namespace

void bind_mesh_morph(py::module_& m) {
  py::class_<MeshPiece>(m, "MeshPiece", "One mesh of a 3D growth morph: fixed faces, moving vertices.")
      .def_property_readonly("faces", [](const MeshPiece& p) { return faces_array(p.faces()); })
      .def_property_readonly("visible", [](const MeshPiece& p) { return py::make_tuple(p.visible_from(), p.visible_to()); })
      .def_property_readonly("vertex_count", &MeshPiece::vertex_count)
      .def_property_readonly("topological_distance", [](const MeshPiece& p) {
        const auto& d = p.topological_distance();
        return py::array_t<std::int32_t>(py::ssize_t(d.size()), d.data());
      })
      .def("sample", [](const MeshPiece& p, const DoubleArray& times, const std::string& interp) {
        if (times.ndim() != 1) throw InputError("times must be a 1-D array");
        Interpolation mode = parse_interpolation(interp);
        const py::ssize_t T = times.shape(0), K = py::ssize_t(p.vertex_count());
        py::array_t<double> out({T, K, py::ssize_t(3)});
        const double* ts = times.data();
        double* o = out.mutable_data();
        {
          py::gil_scoped_release release;
          p.sample(ts, std::size_t(T), mode, o);
        }
        return out;
      }, py::arg("times"), py::arg("interpolation") = name(kDefaultInterpolation));

  std::vector<std::string> methods_3d;
  for (GrowthMethod g : kMeshGrowthMethods) methods_3d.push_back(name(g));
  m.attr("GROWTH_METHODS_3D") = py::tuple(py::cast(methods_3d));
  m.attr("DEFAULT_METHOD_3D") = name(MeshMorphOptions{}.method);

  py::class_<MeshMorph>(m, "MeshMorph", "A 3D growth morph: pieces, repairs, info.")
      .def_readonly("pieces", &MeshMorph::pieces)
      .def_readonly("repairs", &MeshMorph::repairs)
      .def_property_readonly("info", [](const MeshMorph& mm) {
        py::dict d;
        d["chain_vertices"] = mm.info.chain_vertices;
        d["absorbed_parts"] = mm.info.absorbed_parts;
        d["grown_parts"] = mm.info.grown_parts;
        d["contained"] = mm.info.contained;
        return d;
      });

  m.def("morph_meshes", [](const py::tuple& source, const py::tuple& target, const std::string& method,
                           std::optional<double> edge_length, std::optional<py::function> progress) {
    MeshMorphOptions opt;
    opt.method = parse_growth_method(method);
    if (edge_length && !(*edge_length > 0)) throw InputError("edge_length must be a positive number");
    opt.edge_length = edge_length.value_or(0.0);
    TriangleMesh a = to_mesh(source, "source"), b = to_mesh(target, "target");
    ProgressBridge bridge(std::move(progress));
    opt.progress = bridge.callback();
    MeshMorph result;
    bridge.run([&] { result = morph_meshes(a, b, opt); });
    return result;
  }, py::arg("source"), py::arg("target"), py::arg("method") = name(MeshMorphOptions{}.method), py::arg("edge_length") = py::none(),
     py::arg("progress") = py::none(), "Growth morph between closed triangle meshes (V,F) pairs.");

  m.def("closest_points", [](const py::tuple& mesh, const DoubleArray& queries) {
    TriangleMesh tm = to_mesh(mesh, "mesh");
    std::vector<Vec3> q = to_points3(queries);
    std::vector<Vec3> out;
    {
      py::gil_scoped_release release;
      out = closest_points(tm, q);
    }
    py::array_t<double> arr({py::ssize_t(out.size()), py::ssize_t(3)});
    std::memcpy(arr.mutable_data(), out.data(), out.size() * sizeof(Vec3));
    return arr;
  }, py::arg("mesh"), py::arg("queries"), "Closest points (Q,3) on a (V,F) surface.");

  m.def("points_inside", [](const py::tuple& mesh, const DoubleArray& queries) {
    TriangleMesh tm = to_mesh(mesh, "mesh");
    std::vector<Vec3> q = to_points3(queries);
    std::vector<char> inside;
    {
      py::gil_scoped_release release;
      inside = points_inside(tm, q);
    }
    py::array_t<bool> out(py::ssize_t(inside.size()));
    for (std::size_t i = 0; i < inside.size(); ++i) out.mutable_data()[i] = inside[i];
    return out;
  }, py::arg("mesh"), py::arg("queries"), "Whether each point (Q,3) is strictly inside the closed mesh.");

  m.def("self_intersecting_pairs", [](const py::tuple& mesh) {
    TriangleMesh tm = to_mesh(mesh, "mesh");
    py::gil_scoped_release release;
    return self_intersecting_pairs(tm);
  }, py::arg("mesh"), "Intersecting face pairs, without adjacent or collapsed faces.");

  py::module_ hooks = m.attr("testing");
  hooks.def("boolean_operations_seconds", [](const py::tuple& a, const py::tuple& b) {
    TriangleMesh ma = to_mesh(a, "source"), mb = to_mesh(b, "target");
    py::gil_scoped_release release;
    return testing::boolean_operations_seconds(ma, mb);
  }, py::arg("source"), py::arg("target"), "Benchmark baseline: CGAL's four Boolean operations, seconds.");

  m.def("read_mesh", [](const std::string& path) {
    TriangleMesh mesh;
    {
      py::gil_scoped_release release;
      mesh = read_mesh(path);
    }
    py::array_t<double> V({py::ssize_t(mesh.vertices.size()), py::ssize_t(3)});
    auto v = V.mutable_unchecked<2>();
    for (std::size_t i = 0; i < mesh.vertices.size(); ++i)
      for (int k = 0; k < 3; ++k) v(py::ssize_t(i), k) = mesh.vertices[i][k];
    return py::make_tuple(V, faces_array(mesh.faces));
  }, py::arg("path"), "Reads OFF, OBJ, PLY or STL: (vertices (V,3), triangles (F,3)).");
}

}  // namespace coremorph
