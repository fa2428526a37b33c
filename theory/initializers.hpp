// Check 7 of issue 3: the three orthonormal inits of nn::OrthoProjection (QR, SVD, polar).
//   init_orthonormal  each gives B^T B = I to 1e-12 in float64 (computed twice: by Eigen and
//                     by a plain triple loop);
//   init_uniform      each column is uniform on the sphere as far as one statistic shows: a
//                     coordinate x of a uniform unit vector in R^D has (1 + x) / 2 ~
//                     Beta((D - 1)/2, (D - 1)/2), and the Kolmogorov-Smirnov distance of
//                     the drawn coordinates to that law stays below the 0.1% critical value
//                     1.949 / sqrt(n). The law's CDF is in closed form for odd D; its twin is
//                     Simpson quadrature of the density.
#pragma once

#include <cstdint>
#include <functional>
#include <string>
#include <utility>
#include <vector>

#include "tensor/rng.hpp"
#include "tensor/tensor.hpp"
#include "theory/check.hpp"

namespace orthorl::theory {

// Draws a (D, k) basis.
using BasisSource = std::function<Tensor64(int d, int k, Rng& rng)>;

struct InitConfig {
  std::vector<std::pair<std::string, BasisSource>> sources;             // named inits under test
  std::vector<std::pair<int, int>> shapes{{9, 4}, {64, 8}, {256, 32}};  // init_orthonormal
  int draws = 10;      // init_orthonormal: bases per source and shape
  int d = 9;           // init_uniform: odd D
  int k = 4;           // init_uniform: columns per basis
  int samples = 3000;  // init_uniform: one coordinate per drawn basis
  uint64_t seed = 7;
};

// QR, SVD and polar, each through nn::OrthoProjection in mode fixed.
InitConfig init_defaults();

// P(x <= t) for a coordinate x of a uniform unit vector in R^D, odd D >= 3, closed form.
double sphere_coordinate_cdf(int d, double t);

Check init_orthonormal(const InitConfig& cfg = init_defaults());
Check init_uniform(const InitConfig& cfg = init_defaults());

}  // namespace orthorl::theory
