#include <cstring>

#include "bindings.hpp"
#include "coremorph/errors.hpp"
#include "coremorph/face_space.hpp"

namespace coremorph {
namespace {

template <class T>
py::tuple run(const py::array_t<T, py::array::c_style | py::array::forcecast>& x, std::size_t k) {
  if (x.ndim() != 2) throw InputError("PCA samples must be an (n, d) array");
  std::size_t n = std::size_t(x.shape(0)), d = std::size_t(x.shape(1));
  Pca p;
  {
    py::gil_scoped_release release;
    p = pca(x.data(), n, d, k);
  }
  py::array_t<double> mean{py::ssize_t(d)};
  std::memcpy(mean.mutable_data(), p.mean.data(), d * sizeof(double));
  py::array_t<double> comps({py::ssize_t(k), py::ssize_t(d)});
  for (std::size_t c = 0; c < k; ++c) std::memcpy(comps.mutable_data() + c * d, p.components[c].data(), d * sizeof(double));
  return py::make_tuple(mean, comps, py::array_t<double>(py::ssize_t(k), p.stddev.data()),
                        py::array_t<double>(py::ssize_t(k), p.explained.data()));
}

}  // namespace

void bind_face_space(py::module_& m) {
  m.def("pca", [](py::array samples, std::size_t k) {
    if (samples.dtype().is(py::dtype::of<float>()))
      return run<float>(samples.cast<py::array_t<float, py::array::c_style | py::array::forcecast>>(), k);
    return run<double>(samples.cast<DoubleArray>(), k);
  }, py::arg("samples"), py::kw_only(), py::arg("components"),
     "PCA of (n, d) samples: (mean (d,), components (k, d), stddev (k,), explained (k,)).");
}

}  // namespace coremorph
