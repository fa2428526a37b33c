#include <doctest/doctest.h>

#include <cmath>
#include <stdexcept>
#include <vector>

#include "tensor/rng.hpp"

using orthorl::Rng;

TEST_CASE("xoshiro256** matches the reference implementation's outputs for state {1,2,3,4}") {
  Rng r;
  r.set_state({{1, 2, 3, 4}, 0, false});
  CHECK(r.next() == 11520ull);
  CHECK(r.next() == 0ull);
  CHECK(r.next() == 1509978240ull);
  CHECK(r.next() == 1215971899390074240ull);
}

TEST_CASE("seeding rule gives pinned first outputs (known answers)") {
  Rng r(42);
  CHECK(r.next() == 724465786356705809ull);
  CHECK(r.next() == 6585763957715291552ull);
  CHECK(r.next() == 15564349223192924965ull);
  CHECK(r.next() == 11473197654769140026ull);
}

TEST_CASE("streams of one seed and seeds of one stream differ") {
  CHECK(Rng(7, 0).next() != Rng(7, 1).next());
  CHECK(Rng(7, 0).next() != Rng(8, 0).next());
  CHECK(Rng(7, 3).next() == Rng(7, 3).next());
}

TEST_CASE("uniform samplers stay in [0, 1) and have the right mean") {
  Rng r(1);
  double sum = 0, sumf = 0;
  const int n = 200000;
  for (int i = 0; i < n; ++i) {
    const double u = r.uniform();
    const float f = r.uniform_float();
    REQUIRE(u >= 0.0);
    REQUIRE(u < 1.0);
    REQUIRE(f >= 0.0f);
    REQUIRE(f < 1.0f);
    sum += u;
    sumf += f;
  }
  CHECK(std::abs(sum / n - 0.5) < 0.005);
  CHECK(std::abs(sumf / n - 0.5) < 0.005);
}

TEST_CASE("integer(n) is uniform over [0, n) and rejects n = 0") {
  Rng r(2);
  std::vector<int> counts(7, 0);
  const int n = 70000;
  for (int i = 0; i < n; ++i) {
    const uint64_t v = r.integer(7);
    REQUIRE(v < 7);
    ++counts[v];
  }
  for (int c : counts) CHECK(std::abs(c - n / 7) < 400);  // ~4.4 sigma
  CHECK_THROWS_AS(r.integer(0), std::invalid_argument);
}

TEST_CASE("normal() has mean 0 and variance 1") {
  Rng r(3);
  double s = 0, s2 = 0;
  const int n = 200000;
  for (int i = 0; i < n; ++i) {
    const double x = r.normal();
    s += x;
    s2 += x * x;
  }
  CHECK(std::abs(s / n) < 0.01);
  CHECK(std::abs(s2 / n - 1.0) < 0.02);
}

TEST_CASE("categorical follows its weights and rejects bad weights") {
  Rng r(4);
  const std::vector<double> w = {1.0, 0.0, 3.0};
  std::vector<int> counts(3, 0);
  for (int i = 0; i < 40000; ++i) ++counts[r.categorical(w)];
  CHECK(counts[1] == 0);
  CHECK(std::abs(counts[2] / 40000.0 - 0.75) < 0.01);
  const std::vector<double> bad = {-1.0, 2.0};
  CHECK_THROWS_AS(r.categorical(bad), std::invalid_argument);
  const std::vector<double> zero = {0.0, 0.0};
  CHECK_THROWS_AS(r.categorical(zero), std::invalid_argument);
}

TEST_CASE("state round trip resumes the same stream, including the normal spare") {
  Rng r(5);
  r.normal();  // leaves a spare
  const auto st = r.state();
  const double a = r.normal(), b = r.uniform();
  Rng q;
  q.set_state(st);
  CHECK(q.normal() == a);
  CHECK(q.uniform() == b);
}
