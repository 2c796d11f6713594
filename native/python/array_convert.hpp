#pragma once
// Conversions between numpy arrays and the core's plain vectors, shared by every bind_*.cpp.
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>

#include <cmath>
#include <cstdint>
#include <string>
#include <vector>

#include "coremorph/errors.hpp"
#include "coremorph/polygon_morph.hpp"
#include "coremorph/types.hpp"

namespace coremorph {

namespace py = pybind11;
using DoubleArray = py::array_t<double, py::array::c_style | py::array::forcecast>;
using IndexArray = py::array_t<std::int64_t, py::array::c_style | py::array::forcecast>;

/// Throws InputError naming `what` unless `a` is (N, cols).
void check_shape(const DoubleArray& a, py::ssize_t cols, const std::string& what);

/// (N,2) → N points; throws InputError naming `what` on a wrong shape.
std::vector<Vec2> to_vec2(const DoubleArray& a, const std::string& what);
/// (N,3) → N points; throws InputError naming `what` on a wrong shape.
std::vector<Vec3> to_vec3(const DoubleArray& a, const std::string& what);
/// (F,3) vertex indices into `vertex_count` vertices; throws InputError naming `what` and the
/// first index out of range.
std::vector<Tri> to_triangles(const IndexArray& a, std::size_t vertex_count, const std::string& what);

py::array_t<double> from_vec2(const std::vector<Vec2>& points);  // (N,2)
py::array_t<double> from_vec3(const std::vector<Vec3>& points);  // (N,3)
py::array_t<std::int32_t> from_triangles(const std::vector<Tri>& faces);  // (F,3)

/// Frames (T, K, dim) of anything with vertex_count() and sample(times, T, mode, out), computed
/// without the GIL; `times` must be a finite 1-D array.
template <class Morph>
py::array_t<double> sample_frames(const Morph& morph, const DoubleArray& times, const std::string& interpolation,
                                  py::ssize_t dim) {
  if (times.ndim() != 1) throw InputError("times must be a 1-D array");
  const Interpolation mode = parse_interpolation(interpolation);
  for (py::ssize_t k = 0; k < times.shape(0); ++k)
    if (!std::isfinite(times.at(k))) throw InputError("times must be finite");
  const py::ssize_t T = times.shape(0), K = py::ssize_t(morph.vertex_count());
  py::array_t<double> out({T, K, dim});
  const double* ts = times.data();
  double* o = out.mutable_data();
  {
    py::gil_scoped_release release;
    morph.sample(ts, std::size_t(T), mode, o);
  }
  return out;
}

}  // namespace coremorph
