#pragma once
// PCA face space (report ch. 5 and 8; Blanz & Vetter): principal components of n samples.
#include <cstddef>
#include <cstdint>
#include <vector>

namespace coremorph {

struct Pca {
  std::vector<double> mean;                     ///< d
  std::vector<std::vector<double>> components;  ///< k × d, orthonormal
  std::vector<double> stddev;                   ///< k: standard deviation along each component
  std::vector<double> explained;                ///< k: share of the total variance, decreasing
};

/// PCA of n samples of d values: samples is n×d, row-major; k ≤ n − 1 components. The SVD is
/// of the n×n Gram matrix (Eigen BDCSVD), so d can be large (textures) without a d×n
/// decomposition. Throws InputError for n < 2 or k > n − 1.
Pca pca(const double* samples, std::size_t n, std::size_t d, std::size_t k);
Pca pca(const float* samples, std::size_t n, std::size_t d, std::size_t k);

}  // namespace coremorph
