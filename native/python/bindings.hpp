#pragma once
// One bind_<area>() per public header; module.cpp calls them all.
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>

#include <functional>
#include <optional>
#include <string>

namespace coremorph {

namespace py = pybind11;
using DoubleArray = py::array_t<double, py::array::c_style | py::array::forcecast>;

/// Rows of an (N, cols) float64 array; throws InputError naming `what` on a wrong shape.
void check_shape(const DoubleArray& a, py::ssize_t cols, const std::string& what);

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

void bind_polygon_morph(py::module_& m);
void bind_mesh_morph(py::module_& m);
void bind_face_composite(py::module_& m);
void bind_face_space(py::module_& m);

}  // namespace coremorph
