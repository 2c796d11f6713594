// The _native extension module: plain arrays in, plain arrays out.
#include <pybind11/pybind11.h>

#include <csignal>
#include <exception>
#include <new>
#include <string>

#include "bindings.hpp"
#include "coremorph/errors.hpp"

namespace py = pybind11;

PYBIND11_MODULE(_native, m) {
  m.doc() = "coremorph native core (CGAL, Eigen). Use the coremorph package, not this module.";
  // InputError is a ValueError subclass; any other std::exception becomes RuntimeError
  // (pybind11's default translation), so nothing escapes to abort the host.
  py::register_exception<coremorph::InputError>(m, "InputError", PyExc_ValueError);
  // Running out of memory is a MemoryError that says so; any other failure of the native code
  // (CGAL::Failure_exception included) a RuntimeError marked as internal. Registered after
  // InputError's translator, so it is tried first and passes InputError on.
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const coremorph::InputError&) {
      throw;
    } catch (const std::bad_alloc&) {
      PyErr_SetString(PyExc_MemoryError, "coremorph ran out of memory: the input is too large for this machine");
    } catch (const py::builtin_exception&) {
      throw;
    } catch (const std::exception& e) {
      PyErr_SetString(PyExc_RuntimeError, (std::string("coremorph internal error: ") + e.what()).c_str());
    }
  });
  // Hooks for tests and benchmarks only, apart from the API; the bind_* functions add theirs.
  py::module_ testing = m.def_submodule("testing", "Test and benchmark hooks; not part of the API.");
  testing.def("crash", [] { std::raise(SIGSEGV); },
              "Raises SIGSEGV in the native code, as a native defect would (tests of crash protection).");
  coremorph::bind_polygon_morph(m);
  coremorph::bind_region_morph(m);
  coremorph::bind_mesh_morph(m);
  coremorph::bind_face_composite(m);
  coremorph::bind_face_space(m);
  coremorph::bind_point_queries(m);
  coremorph::name_wrong_arguments(m);
}
