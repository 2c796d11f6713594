#pragma once
// One bind_<area>() per public header; module.cpp calls them all.
#include <pybind11/pybind11.h>

#include <functional>
#include <optional>
#include <string>
#include <vector>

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

/// Binds a plain info struct as a read-only record: each field() is an attribute, and done()
/// adds what users expect of a record: as_dict() (for JSON), mapping access by field name (so
/// scripts written against the earlier dicts keep working), == and a repr.
template <class T>
class RecordBinder {
 public:
  RecordBinder(py::module_& m, const char* name, const char* doc) : cls_(m, name, doc) {}

  template <class M>
  RecordBinder& field(const char* name, M T::*member, const char* doc) {
    cls_.def_readonly(name, member, doc);
    fields_.emplace_back(name);
    return *this;
  }
  template <class Getter>
  RecordBinder& computed(const char* name, Getter getter, const char* doc) {
    cls_.def_property_readonly(name, getter, doc);
    fields_.emplace_back(name);
    return *this;
  }
  void done() {
    auto to_dict = [fields = fields_](const py::object& self) {
      py::dict d;
      for (const std::string& f : fields) d[py::str(f)] = self.attr(f.c_str());
      return d;
    };
    cls_.def("as_dict", to_dict, "The fields as a plain dict (for JSON).")
        .def("__getitem__", [to_dict](const py::object& self, const std::string& key) -> py::object {
          py::dict d = to_dict(self);
          if (!d.contains(key)) throw py::key_error(key);
          return d[py::str(key)];
        }, py::arg("key"))
        .def("__eq__", [to_dict](const py::object& a, const py::object& b) {
          return py::isinstance<T>(b) && to_dict(a).equal(to_dict(b));
        }, py::arg("other"))
        .def("__repr__", [to_dict](const py::object& self) {
          std::string out = std::string(py::str(py::type::handle_of(self).attr("__name__"))) + "(";
          bool first = true;
          for (auto item : to_dict(self)) {
            out += (first ? "" : ", ") + std::string(py::str(item.first)) + "=" + std::string(py::repr(item.second));
            first = false;
          }
          return out + ")";
        });
  }

 private:
  py::class_<T> cls_;
  std::vector<std::string> fields_;
};

void bind_polygon_morph(py::module_& m);
void bind_region_morph(py::module_& m);
void bind_mesh_morph(py::module_& m);
void bind_face_composite(py::module_& m);
void bind_face_space(py::module_& m);
void bind_point_queries(py::module_& m);
/// Wraps every public function, method and constructor of `m` (its submodules too) so that a
/// misspelled keyword, or a keyword-only argument given by position, raises a TypeError that
/// names it. Called last, once everything is bound.
void name_wrong_arguments(py::module_& m);

}  // namespace coremorph
