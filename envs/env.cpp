#include "envs/env.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <stdexcept>

#include "tensor/archive.hpp"
#include "tensor/rng.hpp"

namespace orthorl::envs {

namespace {

// The shortest text that reads back to v: as a float when v is one (every float32 bound is).
std::string number(double v) {
  char buf[32];
  const float f = float(v);
  const std::to_chars_result r = double(f) == v ? std::to_chars(buf, buf + sizeof buf, f)
                                                : std::to_chars(buf, buf + sizeof buf, v);
  return std::string(buf, r.ptr);
}

std::string interval(double lo, double hi) { return "[" + number(lo) + ", " + number(hi) + "]"; }

std::string list(std::span<const double> xs) {
  std::string s = "[";
  for (size_t i = 0; i < xs.size(); ++i) s += (i ? ", " : "") + number(xs[i]);
  return s + "]";
}

}  // namespace

std::string ActionView::str() const {
  if (is_discrete()) return std::to_string(index());
  std::string s = "[";
  for (size_t i = 0; i < values().size(); ++i) s += (i ? ", " : "") + number(values()[i]);
  return s + "]";
}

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
  // Every extent positive, one bound pair per element, each an interval.
  for (int d : s.shape)
    if (d <= 0) throw std::invalid_argument("Space::box: extent " + std::to_string(d) + " <= 0");
  if (int(s.low.size()) != s.numel() || int(s.high.size()) != s.numel())
    throw std::invalid_argument("Space::box: bounds must have one entry per element");
  for (size_t i = 0; i < s.low.size(); ++i)
    if (!(s.low[i] <= s.high[i]))
      throw std::invalid_argument("Space::box: bounds of element " + std::to_string(i) + " are " +
                                  interval(s.low[i], s.high[i]) + ", not an interval");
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

std::string Space::bounds_str() const {
  if (kind == Kind::kDiscrete) return interval(0, n - 1);
  // One interval when all elements share it, else both lists.
  const bool uniform =
      std::all_of(low.begin(), low.end(), [&](double v) { return v == low[0]; }) &&
      std::all_of(high.begin(), high.end(), [&](double v) { return v == high[0]; });
  if (uniform) return interval(low[0], high[0]);
  return "low " + list(low) + ", high " + list(high);
}

std::string Space::refusal(ActionView action, bool check_bounds) const {
  // The kind first: a Discrete space takes an index, a Box numel floats.
  if (kind == Kind::kDiscrete) {
    if (!action.is_discrete())
      return "a Box action " + action.str() + " for " + str() + "; expected an index";
    if (!contains(action.index()))
      return "action " + std::to_string(action.index()) + " is outside " + str();
    return {};
  }
  if (action.is_discrete())
    return "a Discrete action " + action.str() + " for " + str() + "; expected " +
           std::to_string(numel()) + " floats";
  // Then the size, and each element finite and (if asked) inside its bounds.
  const std::span<const float> v = action.values();
  if (int(v.size()) != numel())
    return "an action of " + std::to_string(v.size()) + " floats for " + str() + "; expected " +
           std::to_string(numel());
  for (size_t i = 0; i < v.size(); ++i) {
    const bool outside = !(v[i] >= low[i] && v[i] <= high[i]);
    if (!std::isfinite(v[i]) || (check_bounds && outside))
      return "action element " + std::to_string(i) + " = " + number(v[i]) + " is " +
             (std::isfinite(v[i]) ? "outside " : "not finite; bounds ") + interval(low[i], high[i]);
  }
  return {};
}

ActionView Space::sample(Rng& rng, std::span<float> box) const {
  if (kind == Kind::kDiscrete) return int(rng.integer(uint64_t(n)));
  if (int(box.size()) < numel())
    throw std::invalid_argument("Space::sample: a buffer of " + std::to_string(box.size()) +
                                " floats for " + str());
  // One uniform per element; rounding to float stays inside the bounds.
  for (int i = 0; i < numel(); ++i) {
    if (!std::isfinite(low[i]) || !std::isfinite(high[i]))
      throw std::invalid_argument("Space::sample: element " + std::to_string(i) + " of " + str() +
                                  " has bounds " + interval(low[i], high[i]) +
                                  "; uniform sampling needs finite ones");
    box[i] = std::clamp(float(rng.uniform(low[i], high[i])), float(low[i]), float(high[i]));
  }
  return std::span<const float>(box.data(), size_t(numel()));
}

std::vector<double> Env::state() const {
  throw std::invalid_argument(id() + ": this environment does not expose its internal state");
}

void Env::set_state(std::span<const double>) {
  throw std::invalid_argument(id() + ": this environment does not accept a state");
}

void Env::archive(Archive&) {
  throw std::invalid_argument(id() + ": this environment does not support checkpoints");
}

std::string Env::snapshot() const {
  Archive ar = Archive::writer();
  const_cast<Env*>(this)->archive(ar);  // writing leaves the env unchanged
  return ar.bytes();
}

void Env::restore(std::string_view bytes) {
  // The env's own snapshot first: bytes refused after a part was read put it back.
  Archive ar = Archive::reader(std::string(bytes), id() + " snapshot");
  const std::string before = snapshot();
  try {
    archive(ar);
    ar.expect_end();
  } catch (...) {
    Archive back = Archive::reader(before, id() + " snapshot");
    archive(back);
    throw;
  }
}

namespace {

template <typename T, typename Show>
void constant(Archive& ar, std::string_view name, const T& value, Show show) {
  T stored = value;
  ar(name, stored);
  if (ar.reading() && stored != value)
    ar.fail(name, "the checkpoint has " + show(stored) + ", this env has " + show(value));
}

}  // namespace

void archive_constant(Archive& ar, std::string_view name, const std::string& value) {
  constant(ar, name, value, [](const std::string& s) { return s; });
}

void archive_constant(Archive& ar, std::string_view name, double value) {
  constant(ar, name, value, number);
}

void archive_constant(Archive& ar, std::string_view name, int value) {
  constant(ar, name, value, [](int v) { return std::to_string(v); });
}

void archive_constant(Archive& ar, std::string_view name, bool value) {
  constant(ar, name, value, [](bool v) { return std::string(v ? "on" : "off"); });
}

}  // namespace orthorl::envs
