#include "envs/env.hpp"

#include <cmath>
#include <stdexcept>

namespace orthorl::envs {

Space Space::discrete(int n) {
  Space s;
  s.kind = Kind::kDiscrete;
  s.n = n;
  s.dtype = "int64";
  return s;
}

Space Space::box(std::vector<int> shape, std::vector<double> low, std::vector<double> high,
                 std::string dtype) {
  Space s;
  s.kind = Kind::kBox;
  s.shape = std::move(shape);
  s.low = std::move(low);
  s.high = std::move(high);
  s.dtype = std::move(dtype);
  if (int(s.low.size()) != s.numel() || int(s.high.size()) != s.numel())
    throw std::invalid_argument("Space::box: bounds must have one entry per element");
  return s;
}

int Space::numel() const {
  if (kind == Kind::kDiscrete) return 1;
  int n = 1;
  for (int d : shape) n *= d;
  return n;
}

bool Space::contains(std::span<const float> x) const {
  if (kind != Kind::kBox || int(x.size()) != numel()) return false;
  for (size_t i = 0; i < x.size(); ++i)
    if (!(x[i] >= low[i] && x[i] <= high[i])) return false;  // NaN fails too
  return true;
}

std::string Space::str() const {
  if (kind == Kind::kDiscrete) return "Discrete(" + std::to_string(n) + ")";
  std::string s = "Box(";
  for (size_t i = 0; i < shape.size(); ++i) s += std::to_string(shape[i]) + (i + 1 < shape.size() || shape.size() == 1 ? "," : "");
  return s + ") " + dtype;
}

std::vector<double> Env::state() const {
  throw std::invalid_argument(id() + ": this environment does not expose its internal state");
}

void Env::set_state(std::span<const double>) {
  throw std::invalid_argument(id() + ": this environment does not accept a state");
}

std::string Env::snapshot() const {
  throw std::invalid_argument(id() + ": this environment does not support checkpoints");
}

void Env::restore(std::string_view) {
  throw std::invalid_argument(id() + ": this environment does not support checkpoints");
}

}  // namespace orthorl::envs
