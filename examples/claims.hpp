// What every example shares: a matrix print and the claims it makes, printed in one form that
// a reader can check by eye and tests/examples reads back:
//   claim <name>: <value> <= <bound>  holds      (or >=, and FAILS when it does not hold)
// main returns claims.exit_code(): 0 when every claim held, 1 otherwise.
#pragma once

#include <cstdio>
#include <string>

#include "tensor/tensor.hpp"

namespace examples {

// A matrix, one row per line, each line indented and prefixed by the row's label.
template <typename T>
void print_matrix(const char* label, const orthorl::TensorT<T>& m, const char* format = "%10.6f") {
  for (int r = 0; r < m.rows(); ++r) {
    std::printf("  %-10s", r == 0 ? label : "");
    for (int c = 0; c < m.cols(); ++c) std::printf(format, double(m.mat()(r, c)));
    std::printf("\n");
  }
}

class Claims {
 public:
  // value <= bound: an error that must vanish.
  void at_most(const std::string& name, double value, double bound) {
    report(name, value, "<=", bound, value <= bound);
  }
  // value >= bound: an effect that must appear.
  void at_least(const std::string& name, double value, double bound) {
    report(name, value, ">=", bound, value >= bound);
  }
  int exit_code() const { return failed_ ? 1 : 0; }

 private:
  void report(const std::string& name, double value, const char* rel, double bound, bool ok) {
    std::printf("claim %s: %.3e %s %.0e  %s\n", name.c_str(), value, rel, bound,
                ok ? "holds" : "FAILS");
    failed_ += !ok;
  }
  int failed_ = 0;
};

}  // namespace examples
