#include "envs/vector_env.hpp"

#include <omp.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "tensor/archive.hpp"
#include "tensor/rng.hpp"

namespace orthorl::envs {

VectorEnv::VectorEnv(int n, const Factory& make_env, int num_threads,
                     std::chrono::nanoseconds parallel_above)
    : threads_(num_threads > 0 ? num_threads : omp_get_max_threads()),
      parallel_above_(parallel_above),
      heavy_steps_(parallel_above.count() == 0 ? kHeavyStepsToSplit : 0) {
  if (n <= 0) throw std::invalid_argument("VectorEnv: n must be >= 1, got " + std::to_string(n));
  if (num_threads < 0)
    throw std::invalid_argument("VectorEnv: num_threads must be >= 0 (0 = OpenMP's default), got " +
                                std::to_string(num_threads));
  envs_.reserve(size_t(n));
  for (int i = 0; i < n; ++i) {
    envs_.push_back(make_env());
    if (!envs_[i]) throw std::invalid_argument("VectorEnv: the factory returned no env");
    if (envs_[i]->observation_space() != envs_[0]->observation_space() ||
        envs_[i]->action_space() != envs_[0]->action_space())
      throw std::invalid_argument("VectorEnv: copy " + std::to_string(i) + " (" + envs_[i]->id() +
                                  ") has other spaces than copy 0 (" + envs_[0]->id() + ")");
  }
  obs_size_ = envs_[0]->observation_space().numel();
  action_size_ = envs_[0]->action_space().numel();
  obs_.assign(size_t(n) * obs_size_, 0.0f);
  final_obs_.assign(size_t(n) * obs_size_, 0.0f);
  rewards_.assign(n, 0.0);
  terminated_.assign(n, 0);
  truncated_.assign(n, 0);
  unstable_.assign(n, 0);
  running_return_.assign(n, 0.0);
  episode_return_.assign(n, 0.0);
  running_length_.assign(n, 0);
  episode_length_.assign(n, 0);
  errors_.assign(n, nullptr);
}

void VectorEnv::reset(uint64_t seed) {
  // Copy i gets its own seed from stream kStreamEnv + i; its later resets continue its stream.
  for (int i = 0; i < num_envs(); ++i) {
    const uint64_t copy_seed = Rng(seed, Rng::kStreamEnv + uint64_t(i)).next();
    envs_[i]->reset(copy_seed, std::span<float>(obs_).subspan(size_t(i) * obs_size_, obs_size_));
  }
  std::copy(obs_.begin(), obs_.end(), final_obs_.begin());
  std::fill(rewards_.begin(), rewards_.end(), 0.0);
  std::fill(terminated_.begin(), terminated_.end(), 0);
  std::fill(truncated_.begin(), truncated_.end(), 0);
  std::fill(unstable_.begin(), unstable_.end(), 0);
  std::fill(running_return_.begin(), running_return_.end(), 0.0);
  std::fill(running_length_.begin(), running_length_.end(), 0);
  std::fill(episode_return_.begin(), episode_return_.end(), 0.0);
  std::fill(episode_length_.begin(), episode_length_.end(), 0);
  started_ = true;
}

void VectorEnv::step(std::span<const int> actions) {
  // Bad input is refused before any copy moves.
  const int n = num_envs();
  if (!started_) throw std::logic_error("VectorEnv: step() before reset()");
  const Space& space = action_space();  // one virtual call, not one per copy
  if (space.kind != Space::Kind::kDiscrete)
    throw std::invalid_argument("VectorEnv: index actions for " + space.str() + "; step with " +
                                std::to_string(action_size_) + " floats per copy");
  if (int(actions.size()) != n)
    throw std::invalid_argument("VectorEnv: got " + std::to_string(actions.size()) +
                                " actions, expected one per copy (" + std::to_string(n) + ")");
  for (int i = 0; i < n; ++i)
    if (!space.contains(actions[i]))
      throw std::invalid_argument("VectorEnv: action " + std::to_string(actions[i]) + " for copy " +
                                  std::to_string(i) + " is outside " + space.str());
  step_all([actions](int i) { return ActionView(actions[i]); });
}

void VectorEnv::step(std::span<const float> actions) {
  // Bad input is refused before any copy moves; the bounds are each copy's to check or clip.
  const int n = num_envs();
  const size_t a = size_t(action_size_);
  if (!started_) throw std::logic_error("VectorEnv: step() before reset()");
  const Space& space = action_space();
  if (space.kind != Space::Kind::kBox)
    throw std::invalid_argument("VectorEnv: float actions for " + space.str() +
                                "; step with one index per copy");
  if (actions.size() != size_t(n) * a)
    throw std::invalid_argument("VectorEnv: got " + std::to_string(actions.size()) +
                                " floats, expected " + std::to_string(n) + " copies x " +
                                std::to_string(a) + " for " + space.str());
  for (int i = 0; i < n; ++i)
    if (const std::string why = space.refusal(actions.subspan(i * a, a), /*check_bounds=*/false);
        !why.empty())
      throw std::invalid_argument("VectorEnv: copy " + std::to_string(i) + ": " + why);
  step_all([actions, a](int i) { return ActionView(actions.subspan(i * a, a)); });
}

template <typename ActionOf>
void VectorEnv::step_all(ActionOf action_of) {
  using Clock = std::chrono::steady_clock;
  const int n = num_envs();
  if (threads_ == 1) {
    for (int i = 0; i < n; ++i) step_copy(i, action_of(i));
  } else if (heavy_steps_ < kHeavyStepsToSplit) {
    const Clock::time_point start = Clock::now();
    for (int i = 0; i < n; ++i) step_copy(i, action_of(i));
    heavy_steps_ = Clock::now() - start >= parallel_above_ ? heavy_steps_ + 1 : 0;
  } else {
#pragma omp parallel num_threads(threads_)
    {
      const int t = omp_get_thread_num(), team = omp_get_num_threads();
      const Clock::time_point start = Clock::now();
      for (int i = int(int64_t(t) * n / team), end = int(int64_t(t + 1) * n / team); i < end; ++i)
        step_copy(i, action_of(i));
      if (t == 0 && (Clock::now() - start) * team < parallel_above_) heavy_steps_ = 0;
    }
  }

  // An exception inside a copy's step is rethrown here, the lowest copy's first.
  for (int i = 0; i < n; ++i)
    if (errors_[i]) {
      const std::exception_ptr e = errors_[i];
      std::fill(errors_.begin(), errors_.end(), nullptr);
      std::rethrow_exception(e);
    }
}

void VectorEnv::step_copy(int i, ActionView action) {
  // Copy i steps into its final_obs row, then resets into or copies to its obs row.
  const size_t o = size_t(obs_size_);
  const std::span<float> fin(final_obs_.data() + i * o, o), next(obs_.data() + i * o, o);
  try {
    const StepResult r = envs_[i]->step(action, fin);
    rewards_[i] = r.reward;
    terminated_[i] = r.terminated;
    truncated_[i] = r.truncated;
    unstable_[i] = r.unstable;
    running_return_[i] += r.reward;
    running_length_[i] += 1;
    if (r.done()) {
      episode_return_[i] = running_return_[i];
      episode_length_[i] = running_length_[i];
      running_return_[i] = 0.0;
      running_length_[i] = 0;
      envs_[i]->reset(std::nullopt, next);
    } else {
      std::copy(fin.begin(), fin.end(), next.begin());
    }
  } catch (...) {
    errors_[i] = std::current_exception();
  }
}

void VectorEnv::archive(Archive& ar) {
  if (!ar.reading()) return archive_fields(ar);
  all_or_nothing([&] { archive_fields(ar); });
}

std::string VectorEnv::snapshot() const {
  Archive ar = Archive::writer();
  const_cast<VectorEnv*>(this)->archive_fields(ar);  // writing leaves the vector env unchanged
  return ar.bytes();
}

void VectorEnv::restore(std::string_view bytes) {
  Archive ar = Archive::reader(std::string(bytes), "VectorEnv snapshot");
  all_or_nothing([&] {
    archive_fields(ar);
    ar.expect_end();
  });
}

template <typename Read>
void VectorEnv::all_or_nothing(const Read& read) {
  // A snapshot first, read back if anything after it throws.
  const std::string before = snapshot();
  try {
    read();
  } catch (...) {
    Archive back = Archive::reader(before, "VectorEnv roll-back");
    archive_fields(back);
    throw;
  }
}

void VectorEnv::archive_fields(Archive& ar) {
  // The sizes must be this vector env's; then every copy, each checked by its own archive().
  const int n = num_envs();
  archive_constant(ar, "num_envs", n);
  archive_constant(ar, "obs_size", obs_size_);
  for (int i = 0; i < n; ++i) ar("envs/" + std::to_string(i), *envs_[size_t(i)]);

  // The buffers the last step wrote and each copy's running episode (copies, assigned after the
  // checks).
  bool started = started_;
  std::vector<float> obs = obs_, final_obs = final_obs_;
  std::vector<double> rewards = rewards_, episode_return = episode_return_,
                      running_return = running_return_;
  std::vector<uint8_t> terminated = terminated_, truncated = truncated_;
  std::vector<int> episode_length = episode_length_, running_length = running_length_;
  ar("started", started)("obs", obs)("final_obs", final_obs)("rewards", rewards);
  ar("terminated", terminated)("truncated", truncated);
  ar("running_return", running_return)("episode_return", episode_return);
  ar("running_length", running_length)("episode_length", episode_length);
  if (!ar.reading()) return;

  // Every buffer of this vector env's size, the flags 0 or 1.
  const auto check_size = [&ar](std::string_view name, size_t stored, size_t expected) {
    if (stored != expected)
      ar.fail(name,
              std::to_string(stored) + " elements stored; expected " + std::to_string(expected));
  };
  const size_t rows = size_t(n) * size_t(obs_size_);
  check_size("obs", obs.size(), rows);
  check_size("final_obs", final_obs.size(), rows);
  check_size("rewards", rewards.size(), n);
  check_size("terminated", terminated.size(), n);
  check_size("truncated", truncated.size(), n);
  check_size("running_return", running_return.size(), n);
  check_size("episode_return", episode_return.size(), n);
  check_size("running_length", running_length.size(), n);
  check_size("episode_length", episode_length.size(), n);
  for (int i = 0; i < n; ++i)
    if (terminated[i] > 1 || truncated[i] > 1)
      ar.fail(terminated[i] > 1 ? "terminated" : "truncated",
              "copy " + std::to_string(i) + " has a flag other than 0 or 1");

  // Into the buffers' own storage, so that views of obs() and the others stay valid.
  started_ = started;
  std::copy(obs.begin(), obs.end(), obs_.begin());
  std::copy(final_obs.begin(), final_obs.end(), final_obs_.begin());
  std::copy(rewards.begin(), rewards.end(), rewards_.begin());
  std::copy(terminated.begin(), terminated.end(), terminated_.begin());
  std::copy(truncated.begin(), truncated.end(), truncated_.begin());
  std::copy(episode_return.begin(), episode_return.end(), episode_return_.begin());
  std::copy(episode_length.begin(), episode_length.end(), episode_length_.begin());
  running_return_ = running_return;
  running_length_ = running_length;
}

}  // namespace orthorl::envs
