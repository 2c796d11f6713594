#pragma once
// One bind_<area>() per public header; module.cpp calls them all.
#include <pybind11/pybind11.h>

#include <functional>
#include <optional>
#include <string>

#include "array_convert.hpp"

namespace coremorph {

/// A Python progress callback made safe to call from native code running without the GIL:
/// it re-acquires the GIL, and a Python error stops further calls and is raised by
/// rethrow_if_failed() once the native work has unwound.
class ProgressBridge {
 public:
  /// Thrown through the native work when the Python callback raised (for example
  /// coremorph.Cancelled), so that the work stops at once. Not a std::exception, so that no
  /// native handler mistakes it for a failure of its own.
  struct Stopped {};

  explicit ProgressBridge(std::optional<py::function> fn) : fn_(std::move(fn)) {}
  std::function<void(double)> callback() {
    if (!fn_) return {};
    return [this](double f) {
      {
        py::gil_scoped_acquire gil;
        if (!error_) {
          try {
            (*fn_)(f);
          } catch (py::error_already_set& e) {
            error_ = std::move(e);
          }
        }
      }
      if (error_) throw Stopped{};
    };
  }
  /// Runs `work` without the GIL; a stop requested by the callback re-raises its Python error.
  template <class Work>
  void run(Work&& work) {
    try {
      py::gil_scoped_release release;
      work();
    } catch (const Stopped&) {
    }
    rethrow_if_failed();
  }
  void rethrow_if_failed() {
    if (error_) throw std::move(*error_);
  }

 private:
  std::optional<py::function> fn_;
  std::optional<py::error_already_set> error_;
};

/// Gives a bound info struct the record behaviour users expect: as_dict(), mapping access by
/// field name (so scripts written against the earlier dicts keep working) and a repr.
template <class T, class ToDict>
void add_record_methods(py::class_<T>& cls, ToDict to_dict) {
  cls.def("as_dict", to_dict, "The fields as a plain dict (for JSON).")
      .def("__getitem__", [to_dict](const T& self, const std::string& key) -> py::object {
        py::dict d = to_dict(self);
        if (!d.contains(key)) throw py::key_error(key);
        return d[py::str(key)];
      })
      .def("__eq__", [to_dict](const T& a, const T& b) { return to_dict(a).equal(to_dict(b)); })
      .def("__repr__", [to_dict](const T& self) {
        std::string out = std::string(py::str(py::type::of<T>().attr("__name__"))) + "(";
        bool first = true;
        for (auto item : to_dict(self)) {
          out += (first ? "" : ", ") + std::string(py::str(item.first)) + "=" + std::string(py::repr(item.second));
          first = false;
        }
        return out + ")";
      });
}

void bind_polygon_morph(py::module_& m);
void bind_mesh_morph(py::module_& m);
void bind_face_composite(py::module_& m);
void bind_face_space(py::module_& m);

}  // namespace coremorph
