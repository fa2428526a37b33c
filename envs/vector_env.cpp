#include "envs/vector_env.hpp"

#include <omp.h>

#include <algorithm>
#include <cstring>
#include <stdexcept>
#include <string>

#include "tensor/rng.hpp"

namespace orthorl::envs {

VectorEnv::VectorEnv(int n, const Factory& make_env, int num_threads) {
  if (n <= 0) throw std::invalid_argument("VectorEnv: n must be >= 1, got " + std::to_string(n));
  if (num_threads < 0)
    throw std::invalid_argument("VectorEnv: num_threads must be >= 0 (0 = OpenMP's default), got " +
                                std::to_string(num_threads));
  team_ = std::make_unique<ThreadTeam>(num_threads > 0 ? num_threads : omp_get_max_threads());
  // Make the copies in order, each on the thread that will step it, block after block: its
  // memory then comes from that thread's malloc arena and never shares a cache line with a copy
  // that another thread steps. Made by one thread, copies and their members would land in chunks
  // that earlier copies' temporaries freed, next to copies of the other block, and two threads
  // stepping their blocks in lockstep would contend for those shared lines at every step.
  envs_.resize(size_t(n));
  const int threads = team_->threads();
  std::exception_ptr failure;
  for (int t = 0; t < threads; ++t) {
    // Block t's items are made by whichever thread is handed exactly that block (non-empty
    // blocks are disjoint, so only one is).
    const int b = ThreadTeam::block_begin(t, threads, n),
              e = ThreadTeam::block_begin(t + 1, threads, n);
    if (b == e) continue;
    if (failure) break;
    team_->run_ranges(n, [&, b, e](int begin, int end) {
      if (begin != b || end != e) return;
      try {
        for (int i = begin; i < end; ++i) envs_[size_t(i)] = make_env();
      } catch (...) {
        failure = std::current_exception();
      }
    });
  }
  if (failure) std::rethrow_exception(failure);
  // Check that the copies agree on their spaces.
  for (int i = 0; i < n; ++i) {
    if (!envs_[i]) throw std::invalid_argument("VectorEnv: the factory returned no env");
    if (envs_[i]->observation_space().str() != envs_[0]->observation_space().str() ||
        envs_[i]->action_space().str() != envs_[0]->action_space().str())
      throw std::invalid_argument("VectorEnv: copy " + std::to_string(i) + " (" + envs_[i]->id() +
                                  ") has other spaces than copy 0 (" + envs_[0]->id() + ")");
  }
  obs_size_ = envs_[0]->observation_space().numel();
  obs_.assign(size_t(n) * obs_size_, 0.0f);
  final_obs_.assign(size_t(n) * obs_size_, 0.0f);
  rewards_.assign(n, 0.0);
  terminated_.assign(n, 0);
  truncated_.assign(n, 0);
  episode_return_.assign(n, 0.0);
  episode_length_.assign(n, 0);
  slots_.assign(n, Slot{});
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
  std::fill(slots_.begin(), slots_.end(), Slot{});
  std::fill(episode_return_.begin(), episode_return_.end(), 0.0);
  std::fill(episode_length_.begin(), episode_length_.end(), 0);
  started_ = true;
}

void VectorEnv::step(std::span<const int> actions) {
  // Bad input is refused before any copy moves.
  const int n = num_envs();
  if (!started_) throw std::logic_error("VectorEnv: step() before reset()");
  if (int(actions.size()) != n)
    throw std::invalid_argument("VectorEnv: got " + std::to_string(actions.size()) +
                                " actions, expected one per copy (" + std::to_string(n) + ")");
  const Space& space = action_space();  // one virtual call, not one per copy
  for (int i = 0; i < n; ++i)
    if (!space.contains(actions[i]))
      throw std::invalid_argument("VectorEnv: action " + std::to_string(actions[i]) + " for copy " +
                                  std::to_string(i) + " is outside " + space.str());

  // Each block of copies steps into its slots, then publishes them. Block 0 steps its copies
  // from the top down, the others bottom up, so that two threads' hardware prefetchers, running
  // ahead of their streams, never run into the other block's rows and copies across the
  // boundary they share and pull away lines that the other thread is writing.
  team_->run_ranges(n, [this, actions](int begin, int end) {
    if (begin == 0) {
      for (int i = end - 1; i >= begin; --i) step_copy(i, actions[i]);
    } else {
      for (int i = begin; i < end; ++i) step_copy(i, actions[i]);
    }
    publish(begin, end);
  });

  // An exception inside a copy's step is rethrown here, the lowest copy's first.
  for (int i = 0; i < n; ++i)
    if (errors_[i]) {
      const std::exception_ptr e = errors_[i];
      std::fill(errors_.begin(), errors_.end(), nullptr);
      std::rethrow_exception(e);
    }
}

void VectorEnv::step_copy(int i, int action) {
  // Copy i steps into its final_obs row, then resets into or copies to its obs row.
  const size_t o = size_t(obs_size_);
  const std::span<float> fin(final_obs_.data() + i * o, o), next(obs_.data() + i * o, o);
  Slot& s = slots_[i];
  try {
    const StepResult r = envs_[i]->step(action, fin);
    s.reward = r.reward;
    s.terminated = r.terminated;
    s.truncated = r.truncated;
    s.running_return += r.reward;
    s.running_length += 1;
    if (r.done()) {
      s.episode_return = s.running_return;
      s.episode_length = s.running_length;
      s.running_return = 0.0;
      s.running_length = 0;
      envs_[i]->reset(std::nullopt, next);
    } else {
      std::copy(fin.begin(), fin.end(), next.begin());
    }
  } catch (...) {
    errors_[i] = std::current_exception();
  }
}

void VectorEnv::publish(int begin, int end) {
  for (int i = begin; i < end; ++i) {
    const Slot& s = slots_[i];
    rewards_[i] = s.reward;
    terminated_[i] = s.terminated;
    truncated_[i] = s.truncated;
    episode_return_[i] = s.episode_return;
    episode_length_[i] = s.episode_length;
  }
}

namespace {

// Length-prefixed byte records, for the snapshot.
template <typename U>
void put_vec(std::string& out, const std::vector<U>& v) {
  const uint64_t n = v.size() * sizeof(U);
  out.append(reinterpret_cast<const char*>(&n), sizeof n);
  out.append(reinterpret_cast<const char*>(v.data()), n);
}

std::string_view take_record(std::string_view& in) {
  uint64_t n;
  if (in.size() < sizeof n) throw std::invalid_argument("VectorEnv snapshot is truncated");
  std::memcpy(&n, in.data(), sizeof n);
  in.remove_prefix(sizeof n);
  if (in.size() < n) throw std::invalid_argument("VectorEnv snapshot is truncated");
  const std::string_view rec = in.substr(0, n);
  in.remove_prefix(n);
  return rec;
}

template <typename U>
void take_vec(std::string_view& in, std::vector<U>& v) {
  const std::string_view rec = take_record(in);
  if (rec.size() != v.size() * sizeof(U))
    throw std::invalid_argument("VectorEnv snapshot does not match this vector env's size");
  std::memcpy(v.data(), rec.data(), rec.size());
}

}  // namespace

std::string VectorEnv::snapshot() const {
  if (!started_) throw std::logic_error("VectorEnv: snapshot() before reset()");
  std::string out;
  const std::vector<int32_t> header = {num_envs(), obs_size_};
  put_vec(out, header);
  for (const auto& e : envs_) {
    const std::string s = e->snapshot();
    put_vec(out, std::vector<char>(s.begin(), s.end()));
  }
  put_vec(out, obs_);
  put_vec(out, final_obs_);
  put_vec(out, rewards_);
  put_vec(out, terminated_);
  put_vec(out, truncated_);
  std::vector<double> running_return(slots_.size());
  std::vector<int> running_length(slots_.size());
  for (size_t i = 0; i < slots_.size(); ++i) {
    running_return[i] = slots_[i].running_return;
    running_length[i] = slots_[i].running_length;
  }
  put_vec(out, running_return);
  put_vec(out, episode_return_);
  put_vec(out, running_length);
  put_vec(out, episode_length_);
  return out;
}

void VectorEnv::restore(std::string_view in) {
  // All or nothing: when a copy refuses its part, every copy goes back to where it was.
  const std::string before = started_ ? snapshot() : std::string();
  try {
    restore_from(in);
  } catch (...) {
    if (!before.empty()) restore_from(before);
    throw;
  }
}

void VectorEnv::restore_from(std::string_view in) {
  std::vector<int32_t> header(2);
  take_vec(in, header);
  if (header[0] != num_envs() || header[1] != obs_size_)
    throw std::invalid_argument("VectorEnv snapshot of " + std::to_string(header[0]) +
                                " copies with observations of " + std::to_string(header[1]) +
                                ", this one has " + std::to_string(num_envs()) + " and " +
                                std::to_string(obs_size_));
  for (auto& e : envs_) e->restore(take_record(in));
  take_vec(in, obs_);
  take_vec(in, final_obs_);
  take_vec(in, rewards_);
  take_vec(in, terminated_);
  take_vec(in, truncated_);
  std::vector<double> running_return(slots_.size());
  std::vector<int> running_length(slots_.size());
  take_vec(in, running_return);
  take_vec(in, episode_return_);
  take_vec(in, running_length);
  take_vec(in, episode_length_);
  if (!in.empty()) throw std::invalid_argument("VectorEnv snapshot has trailing bytes");
  for (size_t i = 0; i < slots_.size(); ++i)
    slots_[i] = Slot{rewards_[i],        running_return[i], episode_return_[i], running_length[i],
                     episode_length_[i], terminated_[i],    truncated_[i]};
  started_ = true;
}

}  // namespace orthorl::envs
