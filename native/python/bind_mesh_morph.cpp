#include <pybind11/functional.h>
#include <pybind11/stl.h>

#include <cmath>
#include <cstring>
#include <optional>

#include "bindings.hpp"
#include "coremorph/errors.hpp"
#include "coremorph/mesh_io.hpp"
#include "coremorph/mesh_morph.hpp"
#include "coremorph/mesh_queries.hpp"
#include "coremorph/sphere_domain.hpp"
#include "coremorph/testing.hpp"

namespace coremorph {
namespace {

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
  TriangleMesh m;
  m.vertices = to_vec3(V, what + " vertices");
  m.faces = to_triangles(F, m.vertices.size(), what);
  return m;
}

// Point queries and self-intersection counts on (V,F) meshes and soups.
void bind_mesh_queries(py::module_& m) {
  m.def("closest_points", [](const py::tuple& mesh, const DoubleArray& queries) {
    TriangleMesh tm = to_mesh(mesh, "mesh");
    std::vector<Vec3> q = to_vec3(queries, "queries");
    std::vector<Vec3> out;
    {
      py::gil_scoped_release release;
      out = closest_points(tm, q);
    }
    return from_vec3(out);
  }, py::arg("mesh"), py::arg("queries"), "Closest points (Q,3) on a (V,F) surface.");

  m.def("closest_on_surface", [](const py::tuple& mesh, const DoubleArray& queries) {
    TriangleMesh tm = to_mesh(mesh, "mesh");
    std::vector<Vec3> q = to_vec3(queries, "queries");
    std::vector<MeshPoint> at;
    {
      py::gil_scoped_release release;
      at = closest_on_surface(tm, q);
    }
    py::array_t<std::int32_t> faces(py::ssize_t(at.size()));
    py::array_t<double> bary({py::ssize_t(at.size()), py::ssize_t(3)});
    for (std::size_t i = 0; i < at.size(); ++i) {
      faces.mutable_data()[i] = at[i].tri;
      for (std::size_t k = 0; k < 3; ++k) bary.mutable_data()[3 * i + k] = at[i].bary[k];
    }
    return py::make_tuple(faces, bary);
  }, py::arg("mesh"), py::arg("queries"), "Closest points on a (V,F) surface as (faces (Q,), barycentric coordinates (Q,3)).");

  m.def("points_inside", [](const py::tuple& mesh, const DoubleArray& queries) {
    TriangleMesh tm = to_mesh(mesh, "mesh");
    std::vector<Vec3> q = to_vec3(queries, "queries");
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

  m.def("soup_crossing_faces", [](const py::tuple& mesh) {
    TriangleMesh tm = to_mesh(mesh, "soup");
    py::gil_scoped_release release;
    return soup_crossing_faces(tm);
  }, py::arg("soup"), "Faces of a triangle soup that cross another (welded by position; neighbours and collapsed faces left out).");

  m.def("winding_numbers", [](const py::tuple& mesh, const DoubleArray& queries) {
    TriangleMesh tm = to_mesh(mesh, "soup");
    std::vector<Vec3> q = to_vec3(queries, "queries");
    std::vector<double> w;
    {
      py::gil_scoped_release release;
      w = winding_numbers(tm, q);
    }
    return py::array_t<double>(py::ssize_t(w.size()), w.data());
  }, py::arg("soup"), py::arg("queries"), "Generalised winding numbers (Q,) of a triangle soup's surface.");
}

// The sphere domain: genus, the conformal map, and remeshing one mesh onto another.
void bind_sphere_domain(py::module_& m) {
  m.def("closed_genus", [](const py::tuple& mesh, const std::string& what) {
    return closed_genus(to_mesh(mesh, what), what);
  }, py::arg("mesh"), py::kw_only(), py::arg("what") = "mesh", "The genus of a closed, connected surface; ValueError otherwise.");

  m.def("sphere_map", [](const py::tuple& mesh, const std::string& what) {
    TriangleMesh tm = to_mesh(mesh, what);
    SphereMap map;
    {
      py::gil_scoped_release release;
      map = sphere_map(tm, what);
    }
    py::dict out;
    out["points"] = from_vec3(map.points);
    out["flipped"] = map.flipped;
    out["worst_area_distortion"] = map.worst_area_distortion;
    out["iterations"] = map.iterations;
    return out;
  }, py::arg("mesh"), py::kw_only(), py::arg("what") = "mesh",
     "Conformal map of a closed genus-0 mesh onto the unit sphere: {points (V,3), flipped, worst_area_distortion, iterations}.");

  m.def("remesh_similar", [](const py::tuple& a, const py::tuple& b, const DoubleArray& landmarks_a,
                             const DoubleArray& landmarks_b, const std::string& name_a, const std::string& name_b) {
    TriangleMesh ma = to_mesh(a, name_a), mb = to_mesh(b, name_b);
    auto marks = [](const DoubleArray& l, const std::string& what) {
      return l.size() == 0 ? std::vector<Vec3>{} : to_vec3(l, what);
    };
    std::vector<Vec3> la = marks(landmarks_a, name_a + " landmarks"), lb = marks(landmarks_b, name_b + " landmarks");
    SimilarRemesh r;
    {
      py::gil_scoped_release release;
      r = remesh_similar(ma, mb, la, lb, name_a, name_b);
    }
    py::dict out;
    out["vertices"] = from_vec3(r.vertices);
    out["by_landmarks"] = r.by_landmarks;
    out["flipped"] = r.flipped;
    out["distortion"] = r.distortion;
    return out;
  }, py::arg("a"), py::arg("b"), py::arg("landmarks_a"), py::arg("landmarks_b"), py::kw_only(), py::arg("name_a") = "A",
     py::arg("name_b") = "B",
     "B remeshed onto A's connectivity through the sphere domain: {vertices (V_A,3), by_landmarks, flipped, distortion}.");
}

// Mesh files, and the benchmark hook on CGAL's Booleans.
void bind_mesh_files(py::module_& m) {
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
    return py::make_tuple(from_vec3(mesh.vertices), from_triangles(mesh.faces));
  }, py::arg("path"), "Reads OFF, OBJ, PLY or STL: (vertices (V,3), triangles (F,3)).");

  m.def("read_textured_obj", [](const std::string& path) {
    TexturedMesh mesh;
    {
      py::gil_scoped_release release;
      mesh = read_textured_obj(path);
    }
    py::object uvs = py::none();
    if (!mesh.corner_uvs.empty()) {
      py::array_t<double> a({py::ssize_t(mesh.corner_uvs.size()), py::ssize_t(3), py::ssize_t(2)});
      std::memcpy(a.mutable_data(), mesh.corner_uvs.data(), mesh.corner_uvs.size() * sizeof(mesh.corner_uvs[0]));
      uvs = a;
    }
    return py::make_tuple(from_vec3(mesh.vertices), from_triangles(mesh.faces), uvs, mesh.material_libraries);
  }, py::arg("path"), "Reads an OBJ: (vertices (V,3), triangles (F,3), corner UVs (F,3,2) or None, mtllib names).");
}

}  // namespace

void bind_mesh_morph(py::module_& m) {
  py::class_<MeshPiece>(m, "MeshPiece", "One mesh of a 3D growth morph: fixed faces, moving vertices.")
      .def_property_readonly("faces", [](const MeshPiece& p) { return from_triangles(p.faces()); })
      .def_property_readonly("source_faces", [](const MeshPiece& p) {
        return py::array_t<std::int32_t>(py::ssize_t(p.source_faces().size()), p.source_faces().data());
      }, "(F,) the face of its input that each face lies in; -1 after remeshing, or on a growth front.")
      .def_property_readonly("source_inputs", [](const MeshPiece& p) {
        return py::array_t<std::int8_t>(py::ssize_t(p.source_inputs().size()),
                                        reinterpret_cast<const std::int8_t*>(p.source_inputs().data()));
      }, "(F,) each face's input, 0 (A) or 1 (B); empty for a piece of one input (A for piece 0, B for piece 1).")
      .def_property_readonly("rest_positions", [](const MeshPiece& p) {
        return p.rest_positions().empty() ? py::array_t<double>(std::vector<py::ssize_t>{0, 3}) : from_vec3(p.rest_positions());
      }, "(K,3) where each vertex lies while its face is shown whole; (0,3) where that is the input's vertices.")
      .def_property_readonly("visible", [](const MeshPiece& p) { return py::make_tuple(p.visible_from(), p.visible_to()); })
      .def_property_readonly("vertex_count", &MeshPiece::vertex_count)
      .def_property_readonly("topological_distance", [](const MeshPiece& p) {
        const auto& d = p.topological_distance();
        return py::array_t<std::int32_t>(py::ssize_t(d.size()), d.data());
      })
      .def("sample", [](const MeshPiece& p, const DoubleArray& times, const std::string& interp) {
        return sample_frames(p, times, interp, 3);
      }, py::arg("times"), py::kw_only(), py::arg("interpolation") = name(kDefaultInterpolation),
         "Positions at the given times: (T, K, 3).");

  std::vector<std::string> methods_3d;
  for (GrowthMethod g : kMeshGrowthMethods) methods_3d.push_back(name(g));
  m.attr("GROWTH_METHODS_3D") = py::tuple(py::cast(methods_3d));
  m.attr("DEFAULT_METHOD_3D") = name(MeshMorphOptions{}.method);
  m.attr("DEFAULT_TIMING_3D") = name(MeshMorphOptions{}.timing);

  RecordBinder<MeshMorphInfo>(m, "MeshMorphInfo", "What the 3D decomposition found.")
      .field("chain_vertices", &MeshMorphInfo::chain_vertices, "Vertices on intersection chains (A's copy).")
      .field("absorbed_parts", &MeshMorphInfo::absorbed_parts, "Surface components of A outside B.")
      .field("grown_parts", &MeshMorphInfo::grown_parts, "Surface components of B outside A.")
      .field("contained", &MeshMorphInfo::contained, "One mesh contains the other.")
      .field("tetrahedra", &MeshMorphInfo::tetrahedra, "Harmonic: tetrahedra of the parts' meshes.")
      .field("seeded_parts", &MeshMorphInfo::seeded_parts, "Harmonic: parts grown from or shrunk to a seed.")
      .field("fanned_parts", &MeshMorphInfo::fanned_parts, "Harmonic: slivers too thin to tetrahedralise, filled from their centroid.")
      .done();

  py::class_<MeshMorph>(m, "MeshMorph", "A 3D growth morph: pieces, repairs, info.")
      .def_readonly("pieces", &MeshMorph::pieces)
      .def_readonly("repairs", &MeshMorph::repairs)
      .def_readonly("info", &MeshMorph::info);

  m.def("morph_meshes", [](const py::tuple& source, const py::tuple& target, const std::string& method,
                           std::optional<double> edge_length, std::optional<py::function> progress,
                           const std::string& timing, std::optional<double> cell_size) {
    MeshMorphOptions opt;
    opt.method = parse_growth_method(method);
    if (edge_length && !(*edge_length > 0)) throw InputError("edge_length must be a positive number");
    opt.edge_length = edge_length.value_or(0.0);
    opt.timing = parse_harmonic_timing(timing);
    if (cell_size && !(*cell_size > 0 && std::isfinite(*cell_size))) throw InputError("cell_size must be a positive number");
    opt.cell_size = cell_size.value_or(0.0);
    TriangleMesh a = to_mesh(source, "source"), b = to_mesh(target, "target");
    ProgressBridge bridge(std::move(progress));
    opt.progress = bridge.callback();
    MeshMorph result;
    bridge.run([&] { result = morph_meshes(a, b, opt); });
    return result;
  }, py::arg("source"), py::arg("target"), py::kw_only(), py::arg("method") = name(MeshMorphOptions{}.method), py::arg("edge_length") = py::none(),
     py::arg("progress") = py::none(), py::arg("timing") = name(MeshMorphOptions{}.timing),
     py::arg("cell_size") = py::none(), "Growth morph between closed triangle meshes (V,F) pairs.");
  bind_mesh_queries(m);
  bind_sphere_domain(m);
  bind_mesh_files(m);
}

}  // namespace coremorph
