// The _native extension module: plain arrays in, plain arrays out.
#include <pybind11/pybind11.h>

#include "bindings.hpp"
#include "coremorph/errors.hpp"

namespace py = pybind11;

PYBIND11_MODULE(_native, m) {
  m.doc() = "coremorph native core (CGAL, Eigen). Use the coremorph package, not this module.";
  // InputError is a ValueError subclass; any other std::exception becomes RuntimeError
  // (pybind11's default translation), so nothing escapes to abort the host.
  py::register_exception<coremorph::InputError>(m, "InputError", PyExc_ValueError);
  coremorph::bind_polygon_morph(m);
  coremorph::bind_mesh_morph(m);
  coremorph::bind_face_composite(m);
  coremorph::bind_face_space(m);
}
