#include "rl/dqn.hpp"

#include <unistd.h>

#include <chrono>
#include <cstring>
#include <cmath>
#include <filesystem>
#include <limits>
#include <sstream>

#include "autograd/ops.hpp"
#include "envs/registry.hpp"
#include "envs/vector_env.hpp"
#include "nn/checkpoint.hpp"
#include "nn/optim.hpp"
#include "rl/build_info.hpp"
#include "rl/effective_rank.hpp"
#include "rl/q_network.hpp"
#include "rl/replay_buffer.hpp"
#include "rl/run_layout.hpp"
#include "rl/run_writer.hpp"
#include "rl/signals.hpp"

namespace orthorl::rl {

// N = training envs, E = evaluation envs, B = batch, O = observation size, A = actions,
// D = encoder width, k = bottleneck width.

void td_targets(const Tensor& reward, const Tensor& not_terminated, const Tensor& q_next,
                double gamma, Tensor& out) {
  const int b = q_next.rows(), a = q_next.cols();
  out.resize(Shape{b, 1});
  for (int i = 0; i < b; ++i) {
    float best = q_next.data()[int64_t(i) * a];
    for (int j = 1; j < a; ++j) best = std::max(best, q_next.data()[int64_t(i) * a + j]);
    out[i] = reward[i] + float(gamma) * not_terminated[i] * best;
  }
}

void store_step(ReplayBuffer& buffer, std::span<const float> obs_before,
                std::span<const int> actions, const envs::VectorEnv& envs) {
  const int o = envs.obs_size();
  const auto next = envs.final_obs();
  for (int i = 0; i < envs.num_envs(); ++i)
    buffer.add(obs_before.subspan(size_t(i) * o, o), actions[i], float(envs.rewards()[i]),
               next.subspan(size_t(i) * o, o), envs.terminated()[i]);
}

namespace {

using Clock = std::chrono::steady_clock;
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr int kMaxRankRows = 2048;  // feature rows kept per evaluation for the effective rank

envs::EnvOptions env_options(const DqnConfig& c) {
  std::vector<std::string> kv;
  std::stringstream ss(c.env_options);
  for (std::string item; std::getline(ss, item, ';');)
    if (!item.empty()) kv.push_back(item);
  return envs::EnvOptions::parse(kv);
}

// Row-wise argmax of (rows, A).
void greedy(const Tensor& q, std::vector<int>& out) {
  const int rows = q.rows(), a = q.cols();
  out.resize(rows);
  for (int i = 0; i < rows; ++i) {
    const float* r = q.data() + int64_t(i) * a;
    out[i] = int(std::max_element(r, r + a) - r);
  }
}

double mean_row_norm(const MatrixRM<float>& x) {
  if (x.rows() == 0) return kNaN;
  return x.cast<double>().rowwise().norm().mean();
}

class DqnTrainer {
 public:
  DqnTrainer(const DqnConfig& c, uint64_t seed, const TrainOptions& opt)
      : c_(c),
        seed_(seed),
        opt_(opt),
        envs_(c.num_envs, [&] { return envs::make(c.env, env_options(c)); }, c.threads),
        eval_envs_(c.test_envs, [&] { return envs::make(c.env, env_options(c)); }, c.threads),
        obs_size_(envs_.obs_size()),
        num_actions_(envs_.action_space().n),
        init_rng_(seed, Rng::kStreamInit),
        projection_rng_(seed, Rng::kStreamProjection),
        rng_(seed, Rng::kStreamAgent),
        online_(obs_size_, num_actions_, c, init_rng_, projection_rng_),
        target_(online_.frozen_copy()),
        params_(nn::parameters<float>(online_)),
        adam_(params_, nn::AdamConfig{c.lr}),
        buffer_(c.buffer_size, obs_size_),
        epsilon_{c.epsilon_start, c.epsilon_final, c.epsilon_anneal_time},
        writer_(opt.out_dir),
        eval_interval_(std::max<int64_t>(1, c.total_timesteps / c.num_evals)) {
    if (envs_.action_space().kind != envs::Space::Kind::kDiscrete)
      throw std::invalid_argument("dqn: env " + c.env + " has a continuous action space; DQN "
                                  "needs a discrete one");
    next_eval_ = eval_interval_;
  }

  TrainResult run() {
    start_ = Clock::now();
    if (opt_.resume) {
      load_checkpoint();
    } else {
      envs_.reset(seed_);
      write_config();
    }
    obs_prev_.resize(size_t(c_.num_envs) * obs_size_);
    while (env_steps_ < c_.total_timesteps) {
      if (stop_requested() || (opt_.stop_at_steps > 0 && env_steps_ >= opt_.stop_at_steps)) {
        save_checkpoint();
        return result("interrupted");
      }
      act_and_store();
      if (env_steps_ > c_.learning_starts && buffer_.size() >= c_.batch_size &&
          env_steps_ % c_.training_interval == 0)
        learn();
      if (env_steps_ % c_.target_update_interval == 0) target_.update_from(online_, c_.tau);
      if (env_steps_ >= next_eval_) {
        evaluate_and_log();
        next_eval_ += eval_interval_;
        if (++evals_done_ % c_.checkpoint_every_evals == 0) save_checkpoint();
      }
    }
    save_checkpoint();
    TrainResult r = result("finished");
    write_summary(r);
    return r;
  }

 private:
  // Epsilon-greedy actions for every training env, one step, and the transitions stored.
  void act_and_store() {
    const double eps = epsilon_(env_steps_);
    const auto obs = envs_.obs();
    std::copy(obs.begin(), obs.end(), obs_prev_.begin());
    // One uniform per env; a random action where it falls below epsilon.
    actions_.resize(c_.num_envs);
    bool need_greedy = false;
    for (int i = 0; i < c_.num_envs; ++i) {
      if (rng_.uniform() < eps) {
        actions_[i] = int(rng_.integer(uint64_t(num_actions_)));
      } else {
        actions_[i] = -1;
        need_greedy = true;
      }
    }
    if (need_greedy) {
      obs_tensor_.resize(Shape{c_.num_envs, obs_size_});
      std::copy(obs.begin(), obs.end(), obs_tensor_.data());
      act_tape_.clear();
      const auto out = online_.forward(act_tape_, act_tape_.leaf(obs_tensor_));
      greedy(act_tape_.value(out.q), greedy_);
      for (int i = 0; i < c_.num_envs; ++i)
        if (actions_[i] < 0) actions_[i] = greedy_[i];
    }
    envs_.step(actions_);
    env_steps_ += c_.num_envs;
    // Store (s, a, r, s', terminated); s' is the step's own observation, final if it ended.
    store_step(buffer_, obs_prev_, actions_, envs_);
    for (int i = 0; i < c_.num_envs; ++i) {
      if (envs_.done(i)) {
        train_return_sum_ += envs_.episode_return()[i];
        ++train_episodes_;
      }
    }
  }

  // One gradient step on a sampled batch: TD targets from the target net, MSE/Huber, Adam.
  void learn() {
    buffer_.sample(c_.batch_size, rng_, batch_);
    tape_.clear();
    // Targets: r + gamma (1 - terminated) max_a' Q_target(s', a').
    const auto next = target_.forward(tape_, tape_.leaf(batch_.next_obs));
    td_targets(batch_.reward, batch_.not_terminated, tape_.value(next.q), c_.gamma, y_);
    // Loss on Q(s, a).
    const auto out = online_.forward(tape_, tape_.leaf(batch_.obs));
    const Var qa = autograd::gather(tape_, out.q, batch_.action);
    const Var y = tape_.leaf(y_);
    const Var loss = c_.loss == "huber" ? autograd::huber(tape_, qa, y) : autograd::mse(tape_, qa, y);
    const double l = tape_.value(loss)[0];
    if (!std::isfinite(l))
      throw std::invalid_argument("dqn: the TD loss is " + format_number(l) + " at env step " +
                                  std::to_string(env_steps_) +
                                  "; stopped without writing these weights (the last good "
                                  "checkpoint is kept)");
    // Update.
    nn::zero_grad(params_);
    tape_.backward(loss);
    if (c_.max_grad_norm > 0) nn::clip_grad_norm(params_, c_.max_grad_norm);
    if (c_.lr_linear_decay)
      adam_.set_lr(c_.lr * (1.0 - double(env_steps_) / double(c_.total_timesteps)));
    adam_.step();
    loss_sum_ += l;
    q_sum_ += tape_.value(qa).array().cast<double>().mean();
    ++updates_;
  }

  // Greedy episodes on the evaluation envs (one full episode each), then one metrics row.
  void evaluate_and_log() {
    const int e = c_.test_envs;
    eval_envs_.reset(kEvalSeed + uint64_t(evals_done_));
    rng_eval_ = Rng(kEvalSeed + uint64_t(evals_done_), Rng::kStreamAgent);
    std::vector<double> returns(e, 0.0);
    std::vector<uint8_t> running(e, 1);
    std::vector<float> zrows, hrows;
    int alive = e, t = 0, rank_rows = 0;
    int z_cols = 0, h_cols = 0;
    while (alive > 0) {
      obs_tensor_.resize(Shape{e, obs_size_});
      std::copy(eval_envs_.obs().begin(), eval_envs_.obs().end(), obs_tensor_.data());
      eval_tape_.clear();
      const auto out = online_.forward(eval_tape_, eval_tape_.leaf(obs_tensor_));
      greedy(eval_tape_.value(out.q), eval_actions_);
      if (c_.test_epsilon > 0)
        for (int i = 0; i < e; ++i)
          if (rng_eval_.uniform() < c_.test_epsilon)
            eval_actions_[i] = int(rng_eval_.integer(uint64_t(num_actions_)));
      // Features of running episodes, every 10th step, for the effective rank and the norms.
      if (t % 10 == 0) {
        const Tensor& z = eval_tape_.value(out.z);
        const Tensor& h = eval_tape_.value(out.h);
        z_cols = z.cols();
        h_cols = h.cols();
        for (int i = 0; i < e && rank_rows < kMaxRankRows; ++i)
          if (running[i]) {
            zrows.insert(zrows.end(), z.data() + int64_t(i) * z_cols,
                         z.data() + int64_t(i + 1) * z_cols);
            hrows.insert(hrows.end(), h.data() + int64_t(i) * h_cols,
                         h.data() + int64_t(i + 1) * h_cols);
            ++rank_rows;
          }
      }
      eval_envs_.step(eval_actions_);
      for (int i = 0; i < e; ++i)
        if (running[i]) {
          returns[i] += eval_envs_.rewards()[i];
          if (eval_envs_.done(i)) running[i] = 0, --alive;
        }
      ++t;
    }
    // Diagnostics of the bottleneck features h (of z for the baseline, where h = z).
    const Eigen::Map<const MatrixRM<float>> z(zrows.data(), rank_rows, z_cols);
    const Eigen::Map<const MatrixRM<float>> h(hrows.data(), rank_rows, h_cols);
    const EffectiveRank rank = effective_rank<float>(h, h_cols);
    double mean = 0, sq = 0;
    for (double r : returns) mean += r;
    mean /= e;
    for (double r : returns) sq += (r - mean) * (r - mean);
    const double wall = seconds_since_start();
    const std::vector<double> row = {
        double(env_steps_),
        wall,
        double(env_steps_ - last_row_steps_) / std::max(1e-9, wall - last_row_wall_),
        mean,
        std::sqrt(sq / e),
        train_episodes_ ? train_return_sum_ / train_episodes_ : kNaN,
        double(train_episodes_),
        updates_ ? loss_sum_ / updates_ : kNaN,
        updates_ ? q_sum_ / updates_ : kNaN,
        epsilon_(env_steps_),
        double(rank.k_eff),
        rank.normalized,
        mean_row_norm(z),
        mean_row_norm(h),
    };
    writer_.add_evaluation(row, env_steps_, returns);
    last_eval_return_ = mean;
    last_row_steps_ = env_steps_;
    last_row_wall_ = wall;
    train_return_sum_ = loss_sum_ = q_sum_ = 0;
    train_episodes_ = updates_ = 0;
    if (opt_.progress) progress_line(mean);
  }

  void progress_line(double last_return) const {
    const double wall = seconds_since_start();
    const double rate = double(env_steps_ - resumed_steps_) / std::max(1e-9, wall);
    const double eta = double(c_.total_timesteps - env_steps_) / std::max(1e-9, rate);
    std::fprintf(stderr, "\r%s seed %llu: %lld/%lld steps  %.0f steps/s  ETA %.0fs  eval %.1f   ",
                 c_.env.c_str(), (unsigned long long)seed_, (long long)env_steps_,
                 (long long)c_.total_timesteps, rate, eta, last_return);
    if (env_steps_ >= c_.total_timesteps) std::fprintf(stderr, "\n");
  }

  double seconds_since_start() const {
    return wall_offset_ + std::chrono::duration<double>(Clock::now() - start_).count();
  }

  TrainResult result(const std::string& status) const {
    TrainResult r;
    r.status = status;
    r.env_steps = env_steps_;
    r.final_eval_return = last_eval_return_;
    r.wall_seconds = seconds_since_start();
    r.metrics = writer_.rows();
    return r;
  }

  void write_config() const {
    nlohmann::json j;
    j["algorithm"] = "dqn";
    j["seed"] = seed_;
    j["config"] = c_;
    j["build"] = build_info();
    writer_.write_config(j);
  }

  void write_summary(const TrainResult& r) const {
    const bool none = c_.projection == "none";
    const auto& last = writer_.rows().back();
    writer_.write_summary({
        {"algorithm", "dqn"},
        {"env", c_.env},
        {"variant", variant_name(c_.projection, c_.k)},
        {"projection", c_.projection},
        {"k", none ? c_.encoder_width : c_.k},
        {"seed", seed_},
        {"status", r.status},
        {"env_steps", r.env_steps},
        {"wall_seconds", r.wall_seconds},
        {"final_eval_return", r.final_eval_return},
        {"final_normalized_effective_rank", last[11]},
        {"final_h_norm", last[13]},
    });
  }

  // Everything the rest of the run depends on, in one atomically written file.
  void save_checkpoint() {
    if (!writer_.enabled()) return;
    nn::Checkpoint ck;
    nn::save_module<float>(ck, "online", online_);
    nn::save_module<float>(ck, "target", target_);
    nn::save_adam(ck, "adam", adam_);
    ck.put("buffer", buffer_.serialize());
    ck.put("envs", envs_.snapshot());
    const Rng::State st = rng_.state();
    ck.put("rng", std::string(reinterpret_cast<const char*>(&st), sizeof st));
    ck.put("writer", writer_.state());
    const nlohmann::json counters = {
        {"env_steps", env_steps_},        {"next_eval", next_eval_},
        {"evals_done", evals_done_},      {"train_return_sum", format_number(train_return_sum_)},
        {"train_episodes", train_episodes_}, {"loss_sum", format_number(loss_sum_)},
        {"q_sum", format_number(q_sum_)}, {"updates", updates_},
        {"last_eval_return", format_number(last_eval_return_)},
        {"last_row_steps", last_row_steps_}, {"last_row_wall", format_number(last_row_wall_)},
        {"wall", format_number(seconds_since_start())}, {"config", c_}, {"seed", seed_}};
    ck.put("counters", counters.dump());
    ck.save(writer_.checkpoint_path());
  }

  void load_checkpoint() {
    const auto ck = nn::Checkpoint::load(writer_.checkpoint_path());
    const auto counters = nlohmann::json::parse(ck.bytes("counters"));
    if (counters.at("config") != nlohmann::json(c_) || counters.at("seed") != seed_)
      throw std::invalid_argument("dqn: the checkpoint in " + writer_.dir() +
                                  " was written by a different config or seed; refusing to "
                                  "resume (start a fresh run directory)");
    nn::load_module<float>(ck, "online", online_);
    nn::load_module<float>(ck, "target", target_);
    nn::load_adam(ck, "adam", adam_);
    buffer_.deserialize(ck.bytes("buffer"));
    envs_.restore(ck.bytes("envs"));
    const std::string& r = ck.bytes("rng");
    ORTHORL_CHECK(r.size() == sizeof(Rng::State), "dqn: corrupt rng state in checkpoint");
    Rng::State st;
    std::memcpy(&st, r.data(), sizeof st);
    rng_.set_state(st);
    writer_.restore(ck.bytes("writer"));
    auto num = [&](const char* key) { return std::strtod(counters.at(key).get<std::string>().c_str(), nullptr); };
    env_steps_ = counters.at("env_steps");
    next_eval_ = counters.at("next_eval");
    evals_done_ = counters.at("evals_done");
    train_return_sum_ = num("train_return_sum");
    train_episodes_ = counters.at("train_episodes");
    loss_sum_ = num("loss_sum");
    q_sum_ = num("q_sum");
    updates_ = counters.at("updates");
    last_eval_return_ = num("last_eval_return");
    last_row_steps_ = counters.at("last_row_steps");
    last_row_wall_ = num("last_row_wall");
    wall_offset_ = num("wall");
    resumed_steps_ = env_steps_;
  }

  const DqnConfig c_;
  const uint64_t seed_;
  const TrainOptions opt_;
  envs::VectorEnv envs_, eval_envs_;
  const int obs_size_, num_actions_;
  Rng init_rng_, projection_rng_, rng_;
  Rng rng_eval_;  // re-seeded per evaluation: kEvalSeed + evaluation index
  QNetwork online_, target_;
  std::vector<nn::Param*> params_;
  nn::Adam adam_;
  ReplayBuffer buffer_;
  nn::LinearSchedule epsilon_;
  RunWriter writer_;
  const int64_t eval_interval_;

  // Reused buffers: a steady-state step allocates nothing.
  Tape<float> tape_, act_tape_, eval_tape_;
  ReplayBuffer::Batch batch_;
  Tensor obs_tensor_, y_;
  std::vector<float> obs_prev_;
  std::vector<int> actions_, greedy_, eval_actions_;

  // Counters and the accumulators of the current metrics row.
  int64_t env_steps_ = 0, next_eval_ = 0, evals_done_ = 0, resumed_steps_ = 0;
  double train_return_sum_ = 0, loss_sum_ = 0, q_sum_ = 0;
  int64_t train_episodes_ = 0, updates_ = 0;
  double last_eval_return_ = kNaN;
  int64_t last_row_steps_ = 0;
  double last_row_wall_ = 0, wall_offset_ = 0;
  Clock::time_point start_;
};

}  // namespace

TrainResult train_dqn(const DqnConfig& config, uint64_t seed, const TrainOptions& options) {
  validate(config);
  if (options.resume && !std::filesystem::exists(options.out_dir + "/checkpoint/state.ckpt"))
    throw std::invalid_argument("--resume: no checkpoint at " + options.out_dir +
                                "/checkpoint/state.ckpt");
  DqnTrainer trainer(config, seed, options);
  return trainer.run();
}

}  // namespace orthorl::rl
