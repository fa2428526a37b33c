#include "envs/mujoco/mujoco_env.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <stdexcept>
#include <string_view>

#include "tensor/archive.hpp"

namespace orthorl::envs {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

// The warning counters a step compares: all but the visual one.
bool is_physics_warning(int w) { return w != mjWARN_VGEOMFULL; }

std::array<int, mjNWARNING> warning_counts(const mjData& d) {
  std::array<int, mjNWARNING> n{};
  for (int w = 0; w < mjNWARNING; ++w) n[w] = d.warning[w].number;
  return n;
}

// A model file of ours by name, or a path as given.
std::string resolve(const std::string& file) {
  return file.find('/') == std::string::npos ? asset_path(file) : file;
}

// The first element of xs that is not finite, or -1.
int first_not_finite(std::span<const double> xs) {
  for (size_t i = 0; i < xs.size(); ++i)
    if (!std::isfinite(xs[i])) return int(i);
  return -1;
}

}  // namespace

MujocoEnv::MujocoEnv(MujocoTask task)
    : task_(std::move(task)), model_(shared_model(resolve(task_.model_file))),
      data_(make_data(*model_)) {
  const mjModel& m = *model_;
  // Actions: the actuators' ctrlrange, float32 as Gymnasium's Box stores it.
  std::vector<double> low(m.nu), high(m.nu);
  for (int i = 0; i < m.nu; ++i) {
    low[i] = double(float(m.actuator_ctrlrange[2 * i]));
    high[i] = double(float(m.actuator_ctrlrange[2 * i + 1]));
  }
  action_space_ = Space::box({m.nu}, std::move(low), std::move(high), "float32");
  obs_space_ = Space::box({task_.obs_size}, std::vector<double>(task_.obs_size, -kInf),
                          std::vector<double>(task_.obs_size, kInf), "float32");
  qpos_before_.resize(m.nq);
  last_obs_.resize(task_.obs_size);
  max_steps_ = task_.max_steps;
  for (const std::string& name : task_.lagged_bodies) {
    const int b = mj_name2id(&m, mjOBJ_BODY, name.c_str());
    if (b < 0)
      throw std::invalid_argument(task_.id + ": the model " + task_.model_file + " has no body '" +
                                  name + "'");
    lagged_.push_back(b);
  }
}

std::vector<double> MujocoEnv::lagged_positions() const {
  std::vector<double> xs;
  for (const int b : lagged_) xs.insert(xs.end(), data_->xpos + 3 * b, data_->xpos + 3 * b + 3);
  xs.insert(xs.end(), data_->xipos, data_->xipos + lagged_xipos_size());
  return xs;
}

void MujocoEnv::put_lagged_positions(std::span<const double> xs) {
  for (size_t i = 0; i < lagged_.size(); ++i)
    std::copy(xs.begin() + 3 * i, xs.begin() + 3 * i + 3, data_->xpos + 3 * lagged_[i]);
  const std::span<const double> xipos = xs.subspan(3 * lagged_.size());
  std::copy(xipos.begin(), xipos.end(), data_->xipos);
}

void MujocoEnv::set_options(const MujocoOptions& options) {
  if (started_) throw std::logic_error(task_.id + ": set_options() after reset()");
  if (options.action_repeat < 1 || options.max_episode_steps < 0)
    throw std::invalid_argument(task_.id + ": action_repeat " +
                                std::to_string(options.action_repeat) + " and max_episode_steps " +
                                std::to_string(options.max_episode_steps) +
                                "; accepted: >= 1 and >= 0 (0: the task's own)");
  repeat_ = options.action_repeat;
  max_steps_ = options.max_episode_steps > 0 ? options.max_episode_steps : task_.max_steps;
}

void MujocoEnv::before_step(std::span<const float>) {}

void MujocoEnv::check_obs_size(std::span<float> obs) const {
  if (int(obs.size()) != task_.obs_size)
    throw std::invalid_argument(task_.id + ": observation buffer has " +
                                std::to_string(obs.size()) + " elements, expected " +
                                std::to_string(task_.obs_size));
}

void MujocoEnv::write_obs(std::span<float> obs) {
  observe(last_obs_);
  std::copy(last_obs_.begin(), last_obs_.end(), obs.begin());
}

void MujocoEnv::add_info(const char* name, double value) { info_.at(n_info_++) = {name, value}; }

void MujocoEnv::reset(std::optional<uint64_t> seed, std::span<float> obs) {
  check_obs_size(obs);
  if (seed) rng_ = Rng(*seed);
  // qpos0 and zero velocity, the task's noise, then the derived quantities.
  mj_resetData(model_.get(), data_.get());
  reset_model(rng_);
  mj_forward(model_.get(), data_.get());
  t_ = 0;
  n_info_ = 0;
  started_ = true;
  ended_ = false;
  write_obs(obs);
}

StepResult MujocoEnv::step(ActionView action, std::span<float> obs) {
  if (!started_) throw std::logic_error(task_.id + ": step() before reset()");
  if (ended_) throw std::logic_error(task_.id + ": step() after the episode ended; call reset()");
  check_obs_size(obs);
  if (const std::string why = action_space_.refusal(action, /*check_bounds=*/false); !why.empty())
    throw std::invalid_argument(task_.id + ": action " + action.str() + " refused: " + why);
  const std::span<const float> a = action.values();

  // The action repeat_ times, until the episode ends: rewards and reward terms summed, the rest
  // the last repeat's. A MuJoCo error (RunError) leaves the simulation mid-step: the episode
  // counts as ended until a reset.
  ended_ = true;
  StepResult r = physics_step(a);
  std::array<InfoItem, kMaxInfo> sum = info_;
  for (int i = 1; i < repeat_ && !r.done(); ++i) {
    const StepResult next = physics_step(a);
    if (next.unstable) {
      r = next;
      break;
    }
    r.reward += next.reward;
    r.terminated = next.terminated;
    r.truncated = next.truncated;
    for (int j = 0; j < n_info_; ++j) {
      const std::string_view name = info_[j].name;
      const bool reward_term = name.starts_with("reward") || name.ends_with("_reward");
      sum[j].value = reward_term ? sum[j].value + info_[j].value : info_[j].value;
    }
  }
  if (repeat_ > 1 && !r.unstable) info_ = sum;
  ended_ = r.done();
  std::copy(last_obs_.begin(), last_obs_.end(), obs.begin());
  return r;
}

StepResult MujocoEnv::physics_step(std::span<const float> a) {
  const mjModel* m = model_.get();
  mjData* d = data_.get();
  // ctrl = the raw action; frame_skip substeps, then the constraint forces once.
  std::copy(d->qpos, d->qpos + m->nq, qpos_before_.begin());
  before_step(a);
  for (int i = 0; i < m->nu; ++i) d->ctrl[i] = a[i];
  const std::array<int, mjNWARNING> before = warning_counts(*d);
  for (int i = 0; i < task_.frame_skip; ++i) mj_step(m, d);
  mj_rnePostConstraint(m, d);
  ++t_;
  n_info_ = 0;

  // A warning counter that moved: MuJoCo reset the state; the episode ends here, last_obs_ kept.
  const std::array<int, mjNWARNING> after = warning_counts(*d);
  for (int w = 0; w < mjNWARNING; ++w)
    if (is_physics_warning(w) && after[w] != before[w]) {
      StepResult r;
      r.truncated = true;
      r.unstable = true;
      return r;
    }

  // The task's reward and termination, then the time limit.
  StepResult r = evaluate(qpos_before_, a);
  r.truncated = t_ >= max_steps_;
  observe(last_obs_);
  return r;
}

std::vector<double> MujocoEnv::state() const {
  const mjModel& m = *model_;
  const mjData& d = *data_;
  std::vector<double> s(d.qpos, d.qpos + m.nq);
  s.insert(s.end(), d.qvel, d.qvel + m.nv);
  s.insert(s.end(), d.qacc_warmstart, d.qacc_warmstart + m.nv);
  const std::vector<double> xs = lagged_positions();
  s.insert(s.end(), xs.begin(), xs.end());
  return s;
}

void MujocoEnv::set_state(std::span<const double> s) {
  const mjModel& m = *model_;
  mjData& d = *data_;
  // Every value checked before anything changes.
  if (!started_) throw std::logic_error(task_.id + ": set_state() before reset()");
  const size_t short_size = size_t(m.nq + m.nv), warm_size = size_t(m.nq + 2 * m.nv);
  const size_t lagged_size = 3 * lagged_.size() + lagged_xipos_size();
  const size_t full_size = warm_size + lagged_size;
  if (s.size() != short_size && s.size() != warm_size && s.size() != full_size)
    throw std::invalid_argument(
        task_.id + ": state has " + std::to_string(s.size()) + " values, expected " +
        std::to_string(short_size) + " (qpos, qvel) or " + std::to_string(warm_size) +
        " (qpos, qvel, qacc_warmstart)" +
        (lagged_size == 0 ? std::string()
                          : " or " + std::to_string(full_size) +
                                " (qpos, qvel, qacc_warmstart, the lagged body positions)"));
  if (const int i = first_not_finite(s); i >= 0)
    throw std::invalid_argument(task_.id + ": state value " + std::to_string(i) + " is " +
                                std::to_string(s[i]) + "; a state must be finite");
  std::copy(s.begin(), s.begin() + m.nq, d.qpos);
  std::copy(s.begin() + m.nq, s.begin() + m.nq + m.nv, d.qvel);
  // mj_forward overwrites the warm start with its own solution and normalises quaternions in
  // qpos: a stored state's qpos and warm start are put back after it, so that the next step
  // starts where the stored trajectory did.
  std::fill(d.qacc_warmstart, d.qacc_warmstart + m.nv, 0.0);
  mj_forward(&m, &d);
  if (s.size() >= warm_size) {
    std::copy(s.begin(), s.begin() + m.nq, d.qpos);
    std::copy(s.begin() + m.nq + m.nv, s.begin() + warm_size, d.qacc_warmstart);
  }
  if (s.size() == full_size && lagged_size > 0) put_lagged_positions(s.subspan(warm_size));
}

std::string MujocoEnv::render() const {
  // One line: the step count, the root's position and speed, the time.
  const mjData& d = *data_;
  char buf[200];
  std::snprintf(buf, sizeof buf, "%s t=%d time=%.3f qpos[0]=%+.4f qpos[1]=%+.4f qvel[0]=%+.4f%s",
                task_.id.c_str(), t_, d.time, d.qpos[0], model_->nq > 1 ? d.qpos[1] : 0.0,
                d.qvel[0], ended_ ? " (ended)" : "");
  return buf;
}

void MujocoEnv::archive(Archive& ar) {
  const mjModel& m = *model_;
  mjData& d = *data_;
  // Copies of the fields: reading assigns them only after every check.
  archive_constant(ar, "id", task_.id);
  std::vector<double> qpos(d.qpos, d.qpos + m.nq), qvel(d.qvel, d.qvel + m.nv);
  std::vector<double> act(d.act, d.act + m.na);
  std::vector<double> warmstart(d.qacc_warmstart, d.qacc_warmstart + m.nv);
  std::vector<double> lagged = lagged_positions();  // the bodies' xpos, then every xipos
  std::vector<double> xipos(lagged.begin() + std::ptrdiff_t(3 * lagged_.size()), lagged.end());
  lagged.resize(3 * lagged_.size());
  double time = d.time;
  Rng rng = rng_;
  int t = t_;
  bool started = started_, ended = ended_;
  ar("qpos", qpos)("qvel", qvel)("act", act)("qacc_warmstart", warmstart)("time", time);
  ar("rng", rng)("t", t)("started", started)("ended", ended);
  if (!lagged_.empty()) ar("lagged_xpos", lagged);
  if (task_.lagged_xipos) ar("lagged_xipos", xipos);
  if (!ar.reading()) return;

  // Sizes and finiteness, the stream, then the step count and flags.
  const std::pair<const char*, const std::vector<double>*> fields[] = {
      {"qpos", &qpos},
      {"qvel", &qvel},
      {"act", &act},
      {"qacc_warmstart", &warmstart},
      {"lagged_xpos", &lagged},
      {"lagged_xipos", &xipos}};
  const size_t sizes[] = {size_t(m.nq), size_t(m.nv), size_t(m.na), size_t(m.nv),
                          3 * lagged_.size(), lagged_xipos_size()};
  for (int f = 0; f < 6; ++f) {
    const auto& [name, values] = fields[f];
    if (values->size() != sizes[f])
      ar.fail(name, std::to_string(values->size()) + " values stored; " + task_.id + " has " +
                        std::to_string(sizes[f]));
    if (const int i = first_not_finite(*values); i >= 0)
      ar.fail(name, "value " + std::to_string(i) + " is " + std::to_string((*values)[i]) +
                        "; a state is finite");
  }
  if (!std::isfinite(time) || time < 0) ar.fail("time", std::to_string(time) + " is not a time");
  const Rng::State r = rng.state();
  if (std::all_of(std::begin(r.s), std::end(r.s), [](uint64_t v) { return v == 0; }))
    ar.fail("rng", "the stream state is all zero");
  if (t < 0 || t > max_steps_)
    ar.fail("t",
            "step " + std::to_string(t) + " is outside [0, " + std::to_string(max_steps_) + "]");
  if (!started && (t != 0 || ended))
    ar.fail("started", "an env never reset has taken no step and has not ended");
  if (t == max_steps_ && !ended)
    ar.fail("ended", "step " + std::to_string(t) + " is the time limit: the episode has ended");

  // The state, then the derived quantities (the warning counters start again from 0).
  mj_resetData(&m, &d);
  std::copy(qpos.begin(), qpos.end(), d.qpos);
  std::copy(qvel.begin(), qvel.end(), d.qvel);
  std::copy(act.begin(), act.end(), d.act);
  d.time = time;
  mj_forward(&m, &d);
  // After mj_forward's own: the stored qpos (it normalised quaternions), the warm start and
  // the lagged positions.
  std::copy(qpos.begin(), qpos.end(), d.qpos);
  std::copy(warmstart.begin(), warmstart.end(), d.qacc_warmstart);
  lagged.insert(lagged.end(), xipos.begin(), xipos.end());
  put_lagged_positions(lagged);
  rng_ = rng;
  t_ = t;
  started_ = started;
  ended_ = ended;
  n_info_ = 0;
  observe(last_obs_);
}

}  // namespace orthorl::envs
