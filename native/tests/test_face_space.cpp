#include "coremorph/face_space.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "coremorph/errors.hpp"

using namespace coremorph;

TEST(FaceSpace, AllComponentsReconstructEverySample) {
  const std::size_t n = 6, d = 40;
  std::mt19937 rng(3);
  std::normal_distribution<double> g;
  std::vector<double> x(n * d);
  for (double& v : x) v = g(rng);
  Pca p = pca(x.data(), n, d, n - 1);
  for (std::size_t i = 0; i < n; ++i) {
    std::vector<double> r = p.mean;
    for (const auto& c : p.components) {
      double coef = 0;
      for (std::size_t j = 0; j < d; ++j) coef += (x[i * d + j] - p.mean[j]) * c[j];
      for (std::size_t j = 0; j < d; ++j) r[j] += coef * c[j];
    }
    for (std::size_t j = 0; j < d; ++j) EXPECT_NEAR(r[j], x[i * d + j], 1e-10);
  }
  double sum = 0;
  for (std::size_t c = 0; c + 1 < p.explained.size(); ++c) EXPECT_GE(p.explained[c], p.explained[c + 1]);
  for (double e : p.explained) sum += e;
  EXPECT_NEAR(sum, 1.0, 1e-12);
}

TEST(FaceSpace, TooManyComponentsIsRefused) {
  std::vector<double> x(3 * 4, 1.0);
  EXPECT_THROW(pca(x.data(), 3, 4, 3), InputError);
}
