#pragma once
// One bind_<area>() per public header; module.cpp calls them all.
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>

#include <string>

namespace coremorph {

namespace py = pybind11;
using DoubleArray = py::array_t<double, py::array::c_style | py::array::forcecast>;

/// Rows of an (N, cols) float64 array; throws InputError naming `what` on a wrong shape.
void check_shape(const DoubleArray& a, py::ssize_t cols, const std::string& what);

void bind_polygon_morph(py::module_& m);
void bind_mesh_morph(py::module_& m);
void bind_face_composite(py::module_& m);
void bind_face_space(py::module_& m);

}  // namespace coremorph
