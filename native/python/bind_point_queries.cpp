#include <cstring>

#include "bindings.hpp"
#include "coremorph/errors.hpp"
#include "coremorph/point_queries.hpp"

namespace coremorph {

void bind_point_queries(py::module_& m) {
  m.def("delaunay_triangles", [](const DoubleArray& points) {
    std::vector<Vec2> p = to_vec2(points, "points");
    std::vector<Tri> t;
    {
      py::gil_scoped_release release;
      t = delaunay_triangles(p);
    }
    return from_triangles(t);
  }, py::arg("points"),
     "Delaunay triangles (T, 3) int32 of (N, 2) points: counter-clockwise, each from its smallest index, sorted.");

  m.def("nearest_neighbours", [](const DoubleArray& sites, const DoubleArray& queries, int k) {
    std::vector<Vec3> s = to_vec3(sites, "sites"), q = to_vec3(queries, "queries");
    Neighbours n;
    {
      py::gil_scoped_release release;
      n = nearest_neighbours(s, q, k);
    }
    std::vector<py::ssize_t> shape{py::ssize_t(q.size()), py::ssize_t(k)};
    py::array_t<double> dist(shape);
    py::array_t<std::int64_t> index(shape);
    std::memcpy(dist.mutable_data(), n.distance.data(), n.distance.size() * sizeof(double));
    for (std::size_t i = 0; i < n.index.size(); ++i) index.mutable_data()[i] = n.index[i];
    return py::make_tuple(dist, index);
  }, py::arg("sites"), py::arg("queries"), py::kw_only(), py::arg("k") = 1,
     "The k nearest of (N, 3) sites to each of (Q, 3) queries: (distances (Q, k), indices (Q, k)), nearest first.");

  m.def("nearest_set_pixels", [](const py::array_t<bool, py::array::c_style | py::array::forcecast>& mask) {
    if (mask.ndim() != 2) throw InputError("nearest set pixels: the mask must be a 2D (H, W) array");
    const int h = int(mask.shape(0)), w = int(mask.shape(1));
    std::vector<std::uint8_t> m8(mask.data(), mask.data() + mask.size());
    std::vector<std::int64_t> flat;
    {
      py::gil_scoped_release release;
      flat = nearest_set_pixels(m8, w, h);
    }
    py::array_t<std::int64_t> rows({py::ssize_t(h), py::ssize_t(w)}), cols({py::ssize_t(h), py::ssize_t(w)});
    for (std::size_t i = 0; i < flat.size(); ++i) {
      rows.mutable_data()[i] = flat[i] / w;
      cols.mutable_data()[i] = flat[i] % w;
    }
    return py::make_tuple(rows, cols);
  }, py::arg("mask"),
     "For each pixel of an (H, W) bool mask, (rows, cols) (H, W) of the nearest True pixel (exact Euclidean).");
}

}  // namespace coremorph
