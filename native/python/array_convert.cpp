#include "array_convert.hpp"

#include <cstring>

namespace coremorph {

void check_shape(const DoubleArray& a, py::ssize_t cols, const std::string& what) {
  if (a.ndim() != 2 || a.shape(1) != cols)
    throw InputError(what + " must be an (N, " + std::to_string(cols) + ") array of coordinates");
}

std::vector<Vec2> to_vec2(const DoubleArray& a, const std::string& what) {
  check_shape(a, 2, what);
  std::vector<Vec2> pts(std::size_t(a.shape(0)));
  auto r = a.unchecked<2>();
  for (py::ssize_t i = 0; i < a.shape(0); ++i) pts[std::size_t(i)] = {r(i, 0), r(i, 1)};
  return pts;
}

std::vector<Vec3> to_vec3(const DoubleArray& a, const std::string& what) {
  check_shape(a, 3, what);
  std::vector<Vec3> pts(std::size_t(a.shape(0)));
  auto r = a.unchecked<2>();
  for (py::ssize_t i = 0; i < a.shape(0); ++i) pts[std::size_t(i)] = {r(i, 0), r(i, 1), r(i, 2)};
  return pts;
}

std::vector<Tri> to_triangles(const IndexArray& a, std::size_t vertex_count, const std::string& what) {
  if (a.ndim() != 2 || a.shape(1) != 3) throw InputError(what + " triangles must be an (F, 3) array of vertex indices");
  std::vector<Tri> faces(std::size_t(a.shape(0)));
  auto f = a.unchecked<2>();
  for (py::ssize_t i = 0; i < a.shape(0); ++i)
    for (int k = 0; k < 3; ++k) {
      const std::int64_t idx = f(i, k);
      if (idx < 0 || idx >= std::int64_t(vertex_count))
        throw InputError(what + ": triangle " + std::to_string(i) + " refers to vertex " + std::to_string(idx) +
                         ", but there are " + std::to_string(vertex_count) + " vertices");
      faces[std::size_t(i)][k] = int(idx);
    }
  return faces;
}

py::array_t<double> from_vec2(const std::vector<Vec2>& points) {
  py::array_t<double> out({py::ssize_t(points.size()), py::ssize_t(2)});
  auto w = out.mutable_unchecked<2>();
  for (std::size_t i = 0; i < points.size(); ++i) w(py::ssize_t(i), 0) = points[i].x, w(py::ssize_t(i), 1) = points[i].y;
  return out;
}

py::array_t<double> from_vec3(const std::vector<Vec3>& points) {
  py::array_t<double> out({py::ssize_t(points.size()), py::ssize_t(3)});
  std::memcpy(out.mutable_data(), points.data(), points.size() * sizeof(Vec3));
  return out;
}

py::array_t<std::int32_t> from_triangles(const std::vector<Tri>& faces) {
  static_assert(sizeof(Tri) == 3 * sizeof(std::int32_t), "Tri must be three packed int32 indices");
  py::array_t<std::int32_t> out({py::ssize_t(faces.size()), py::ssize_t(3)});
  std::memcpy(out.mutable_data(), faces.data(), faces.size() * sizeof(Tri));
  return out;
}

}  // namespace coremorph
