#include "rl/agents/ppo_config.hpp"

#include <cmath>
#include <string>

#include "envs/registry.hpp"
#include "rl/core/run_writer.hpp"

namespace orthorl::rl {

PpoExperiment ppo_defaults(const std::string& env) {
  PpoExperiment c;
  c.run.env = env;
  c.run.total_timesteps = 10'000'000;
  c.run.num_envs = 64;
  c.run.test_envs = 128;
  c.run.num_evals = 100;
  c.network.encoder_layers = 1;
  c.network.encoder_width = 256;
  c.network.conv_filters = 16;
  c.network.conv_kernel = 3;
  c.network.init = nn::Init::kOrthogonal;
  return c;
}

PpoExperiment ppo_mujoco_defaults(const std::string& env) {
  PpoExperiment c;
  // The table's algorithm column for HalfCheetah. Hopper and Walker2d are not in the table
  // (its tasks are Reacher, Pusher, HalfCheetah and Humanoid): they take HalfCheetah's column,
  // whose action repeat (1) and episode length (1000, the v4 time limit) are theirs too.
  PpoConfig& a = c.algo;
  a.num_steps = 20;
  a.update_epochs = 8;
  a.num_minibatches = 32;
  a.gamma = 0.95;
  a.gae_lambda = 0.95;
  a.clip_coef = 0.3;
  a.ent_coef = 1e-3;
  a.vf_coef = 0.5;
  a.max_grad_norm = 0.5;
  a.lr = 3e-4;
  a.anneal_lr = true;
  a.reward_scaling = 1.0;
  a.norm_obs = true;
  a.log_std_init = 0.0;
  // The table's network: a Linear encoder 256 wide with a last dim of 256 (two layers), the
  // actor and the critic 128 wide with 2 layers each, tanh; k = 14 is the paper's recovering k
  // for HalfCheetah (its Table "Bottleneck dimensions used for the representative learning
  // curves"). CleanRL's orthogonal init where the table is silent (the gains of PpoConfig).
  c.network.encoder_layers = 2;
  c.network.encoder_width = 256;
  c.network.head_hidden_layers = 2;
  c.network.head_width = 128;
  c.network.activation = nn::Activation::kTanh;
  c.network.init = nn::Init::kOrthogonal;
  c.network.k = 14;
  // The run, scaled down. The table's 2048 envs x 20 steps (40,960 rows per update) and 5e7
  // steps fill an accelerator; here 64 envs x 20 steps keep its 32 minibatches (of 40 rows)
  // and 8 epochs, so every sample is still used 8 times, and a vector step of 64 MuJoCo envs is
  // heavy enough to run on 2 threads. The budget is CleanRL's ppo_continuous_action.py anchor,
  // 1M steps. 20 evaluations of 8 deterministic episodes of up to 1000 steps cost a sixth of
  // the training steps in env steps, where 100 of 128 would cost twelve times the training.
  c.run.env = env;
  c.run.num_envs = 64;
  c.run.total_timesteps = 1'000'000;
  c.run.test_envs = 8;
  c.run.num_evals = 20;
  return c;
}

PpoExperiment ppo_humanoid_defaults() {
  // HalfCheetah's preset with the table's Humanoid column where it differs: unroll 10,
  // gamma 0.97, reward scaling 0.1 (update epochs 8, minibatches 32, entropy 1e-3, GAE 0.95,
  // clip 0.3, lr 3e-4 annealed and the network are the same). Action repeat 1 and episode
  // length 1000 are Humanoid-v4's own frame skip and time limit. k = 18 is the paper's
  // recovering k for Humanoid (its Table "Bottleneck dimensions used for the representative
  // learning curves").
  PpoExperiment c = ppo_mujoco_defaults("Humanoid-v4");
  PpoConfig& a = c.algo;
  a.num_steps = 10;
  a.gamma = 0.97;
  a.reward_scaling = 0.1;
  c.network.k = 18;
  // The run, scaled down as HalfCheetah's: 128 envs x 10 steps keep the minibatches at 40 rows
  // (1,280 rows in 32), so every sample is used 8 times as in the table's 2048 x 10 / 32. A
  // Humanoid step costs about three HalfCheetah steps and its observation is 22 times longer,
  // so the budget is 1M steps, CleanRL's anchor, as for HalfCheetah.
  c.run.num_envs = 128;
  c.run.total_timesteps = 1'000'000;
  return c;
}

// Reacher-v4: the table's Reacher column over HalfCheetah's (ppo_mujoco_defaults), the same
// scaling to 2 cores.
PpoExperiment ppo_reacher_defaults() {
  PpoExperiment c = ppo_mujoco_defaults("Reacher-v4");
  // Where the column differs from HalfCheetah's: unroll 50, reward scaling 5; its minibatches
  // (32), epochs (8), gamma (0.95) and entropy (1e-3) are HalfCheetah's too. k = 6 is the
  // paper's recovering k for Reacher (Table "Bottleneck dimensions used for the representative
  // learning curves").
  c.algo.num_steps = 50;
  c.algo.reward_scaling = 5.0;
  c.network.k = 6;
  // The column's action repeat 4 and episode length 1000 are Brax's protocol, whose returns do
  // not compare with Gymnasium's; the preset keeps Gymnasium's v4 task (action repeat 1, 50-step
  // episodes), so that returns compare with CleanRL's published Reacher-v4 figure.
  // `--set env_options=action_repeat=4;max_episode_steps=1000` runs the table's protocol.
  // Scaled as HalfCheetah: 64 envs x 50 steps (3,200 rows per update) keep the 32 minibatches
  // (of 100 rows) and 8 epochs; 1M steps. 20 evaluations of 32 deterministic 50-step episodes
  // cost 3% of the training steps.
  c.run.test_envs = 32;
  return c;
}

PpoExperiment ppo_pusher_defaults() {
  // The table's Pusher column over the shared MuJoCo network (ppo_mujoco_defaults): unroll 30,
  // 16 minibatches, 8 epochs, gamma 0.95, entropy 1e-2, reward scaling 5.0, and k = 16, the
  // paper's recovering k for Pusher (its Table "Bottleneck dimensions used for the
  // representative learning curves"). Action repeat 1: every action is one env step, as the
  // env steps. Episode length: Pusher-v4's own time limit of 100 steps, not the table's 1000
  // (Brax's episode, whose returns do not compare with Gymnasium's; REFERENCES.md 5.4).
  PpoExperiment c = ppo_mujoco_defaults("Pusher-v4");
  PpoConfig& a = c.algo;
  a.num_steps = 30;
  a.num_minibatches = 16;
  a.update_epochs = 8;
  a.gamma = 0.95;
  a.ent_coef = 1e-2;
  a.reward_scaling = 5.0;
  c.network.k = 16;
  // The run, scaled down as HalfCheetah's: 64 envs x 30 steps instead of 2048 x 30 keep the 16
  // minibatches (of 120 rows) and 8 epochs, for CleanRL's 1M-step budget. Episodes of 100
  // steps make evaluation cheap: 20 evaluations of 64 episodes are an eighth of the training
  // steps.
  c.run.num_envs = 64;
  c.run.total_timesteps = 1'000'000;
  c.run.test_envs = 64;
  c.run.num_evals = 20;
  return c;
}

namespace {
std::string num(double v) { return format_number(v); }

// PPO acts on a Discrete action space (a categorical policy) or on a Box one with finite bounds
// (a Gaussian policy whose samples are clipped to them); evaluation's epsilon-random actions
// exist for Discrete actions only.
void require_runnable_actions(const RunConfig& c) {
  const envs::Space actions =
      envs::make(c.env, envs::EnvOptions::parse(c.env_option_list()))->action_space();
  if (actions.kind == envs::Space::Kind::kDiscrete) return;
  for (size_t j = 0; j < actions.low.size(); ++j)
    require_config(std::isfinite(actions.low[j]) && std::isfinite(actions.high[j]),
            "env " + c.env + " has " + actions.str() + " actions with bounds " +
                actions.bounds_str() + "; this PPO needs a Discrete action space or a Box with "
                "finite bounds (its Gaussian samples are clipped to them)");
  require_config(c.test_epsilon == 0,
          "test_epsilon = " + num(c.test_epsilon) + " with the " + actions.str() + " actions of " +
              c.env + "; accepted: 0 (epsilon-random evaluation actions are Discrete only)");
}
}  // namespace

void validate(const PpoExperiment& e) {
  validate(e.run);
  validate(e.network);
  require_runnable_actions(e.run);
  const PpoConfig& c = e.algo;
  require_config(c.num_steps >= 1 && c.update_epochs >= 1 && c.num_minibatches >= 1,
                 "num_steps, update_epochs and num_minibatches must be >= 1");
  const int64_t batch = int64_t(e.run.num_envs) * c.num_steps;
  require_config(batch % c.num_minibatches == 0,
          "num_envs num_steps = " + std::to_string(batch) + " is not divisible by "
          "num_minibatches = " + std::to_string(c.num_minibatches) +
          "; accepted: a divisor of num_envs num_steps");
  require_config(batch / c.num_minibatches >= 2,
          "minibatches of " + std::to_string(batch / c.num_minibatches) +
              " rows; accepted: at least 2 (advantages are normalised per minibatch)");
  require_config(c.gamma >= 0 && c.gamma <= 1, "gamma must be in [0, 1], got " + num(c.gamma));
  require_config(c.gae_lambda >= 0 && c.gae_lambda <= 1,
          "gae_lambda must be in [0, 1], got " + num(c.gae_lambda));
  require_config(c.clip_coef > 0, "clip_coef must be > 0, got " + num(c.clip_coef));
  require_config(c.ent_coef >= 0 && c.vf_coef >= 0, "ent_coef and vf_coef must be >= 0");
  require_config(c.max_grad_norm >= 0, "max_grad_norm must be >= 0 (0 = off)");
  require_config(c.lr > 0, "lr must be > 0, got " + num(c.lr));
  require_config(c.adam_eps > 0, "adam_eps must be > 0, got " + num(c.adam_eps));
  require_config(c.encoder_gain > 0 && c.actor_gain > 0 && c.critic_gain > 0,
          "encoder_gain, actor_gain and critic_gain must be > 0");
  require_config(c.obs_clip > 0, "obs_clip must be > 0, got " + num(c.obs_clip));
  require_config(c.reward_scaling > 0 && std::isfinite(c.reward_scaling),
          "reward_scaling must be finite and > 0, got " + num(c.reward_scaling));
  require_config(std::isfinite(c.log_std_init),
          "log_std_init must be finite, got " + num(c.log_std_init));
}

std::vector<std::string> learning_warnings(const PpoExperiment& e) {
  const int64_t rollout = int64_t(e.run.num_envs) * e.algo.num_steps;
  if (e.run.total_timesteps >= rollout) return {};
  return {"total_timesteps = " + std::to_string(e.run.total_timesteps) +
          " is less than one rollout (num_envs num_steps = " + std::to_string(rollout) +
          "): the run collects one whole rollout, " + std::to_string(rollout) +
          " env steps, and updates once; raise --steps or lower num_envs or num_steps"};
}

}  // namespace orthorl::rl
