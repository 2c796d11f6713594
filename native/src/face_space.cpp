#include "coremorph/face_space.hpp"

#include <Eigen/Dense>
#include <Eigen/SVD>

#include <cmath>
#include <string>

#include "coremorph/errors.hpp"

namespace coremorph {
namespace {

template <class T>
Pca pca_impl(const T* x, std::size_t n, std::size_t d, std::size_t k) {
  if (n < 2) throw InputError("PCA needs at least 2 samples");
  if (k > n - 1)
    throw InputError("PCA asked for " + std::to_string(k) + " components, but " + std::to_string(n) +
                     " faces allow at most " + std::to_string(n - 1));
  Pca out;
  out.mean.assign(d, 0.0);
  for (std::size_t i = 0; i < n; ++i)
    for (std::size_t j = 0; j < d; ++j) out.mean[j] += double(x[i * d + j]);
  for (double& m : out.mean) m /= double(n);
  // Gram matrix of the centred samples, streamed so that no centred copy is made.
  Eigen::MatrixXd G = Eigen::MatrixXd::Zero(Eigen::Index(n), Eigen::Index(n));
  for (std::size_t a = 0; a < n; ++a)
    for (std::size_t b = a; b < n; ++b) {
      double s = 0;
      for (std::size_t j = 0; j < d; ++j) s += (double(x[a * d + j]) - out.mean[j]) * (double(x[b * d + j]) - out.mean[j]);
      G(Eigen::Index(a), Eigen::Index(b)) = G(Eigen::Index(b), Eigen::Index(a)) = s;
    }
  Eigen::BDCSVD<Eigen::MatrixXd> svd(G, Eigen::ComputeFullU);
  const Eigen::VectorXd& lambda = svd.singularValues();  // eigenvalues of G, decreasing
  double total = lambda.sum();
  for (std::size_t c = 0; c < k; ++c) {
    double l = lambda(Eigen::Index(c));
    std::vector<double> comp(d, 0.0);
    if (l > 1e-300) {
      for (std::size_t i = 0; i < n; ++i) {
        double u = svd.matrixU()(Eigen::Index(i), Eigen::Index(c));
        for (std::size_t j = 0; j < d; ++j) comp[j] += u * (double(x[i * d + j]) - out.mean[j]);
      }
      double norm = 0;
      for (double v : comp) norm += v * v;
      norm = std::sqrt(norm);
      for (double& v : comp) v /= norm;
    }
    out.components.push_back(std::move(comp));
    out.stddev.push_back(std::sqrt(std::max(l, 0.0) / double(n - 1)));
    out.explained.push_back(total > 0 ? l / total : 0.0);
  }
  return out;
}

}  // namespace

Pca pca(const double* samples, std::size_t n, std::size_t d, std::size_t k) { return pca_impl(samples, n, d, k); }
Pca pca(const float* samples, std::size_t n, std::size_t d, std::size_t k) { return pca_impl(samples, n, d, k); }

}  // namespace coremorph
