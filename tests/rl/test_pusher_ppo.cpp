// The pusher-ppo preset (rl/agents/ppo_config.cpp: ppo_pusher_defaults): the paper's Table
// "Brax MuJoCo (PPO) hyperparameters", Pusher's column, and a resume of a short run on it.
#include <doctest/doctest.h>

#include "rl/agents/ppo.hpp"
#include "rl/experiments/presets.hpp"
#include "run_compare.hpp"
#include "tests/scratch.hpp"

using namespace orthorl;
using namespace orthorl::rl;

TEST_CASE("pusher-ppo is the table's Pusher column on Pusher-v4, with k = 16") {
  const Preset& p = find_preset("pusher-ppo");
  CHECK(p.agent == "ppo");
  const nlohmann::json& c = p.config;
  CHECK(c.at("env") == "Pusher-v4");
  CHECK(c.at("num_steps") == 30);
  CHECK(c.at("update_epochs") == 8);
  CHECK(c.at("num_minibatches") == 16);
  CHECK(c.at("gamma") == 0.95);
  CHECK(c.at("gae_lambda") == 0.95);
  CHECK(c.at("clip_coef") == 0.3);
  CHECK(c.at("ent_coef") == 1e-2);
  CHECK(c.at("vf_coef") == 0.5);
  CHECK(c.at("max_grad_norm") == 0.5);
  CHECK(c.at("lr") == 3e-4);
  CHECK(c.at("anneal_lr") == true);
  CHECK(c.at("reward_scaling") == 5.0);
  CHECK(c.at("norm_obs") == true);
  CHECK(c.at("log_std_init") == 0.0);
  CHECK(c.at("k") == 16);
  CHECK(c.at("encoder_width") == 256);
  CHECK(c.at("encoder_layers") == 2);
  CHECK(c.at("head_width") == 128);
  CHECK(c.at("head_hidden_layers") == 2);
  CHECK(c.at("activation") == "tanh");
  CHECK(c.at("num_envs") == 64);
  CHECK(c.at("total_timesteps") == 1'000'000);
  CHECK(resolve_config({"pusher-ppo", "", {}}).agent == "ppo");
  // HalfCheetah's preset is unchanged by it.
  CHECK(find_preset("halfcheetah-ppo").config == ppo_mujoco_defaults("HalfCheetah-v4").to_json());
}

TEST_CASE("a stopped and resumed pusher-ppo run ends bit-identical to an uninterrupted one") {
  // The preset shrunk: 4 envs x 30 steps (a 100-step episode ends inside the second rollout),
  // 4 minibatches, 2 epochs, 4 iterations, a narrow network.
  PpoExperiment c = ppo_pusher_defaults();
  c.run.num_envs = 4;
  c.algo.num_minibatches = 4;
  c.algo.update_epochs = 2;
  c.run.total_timesteps = 4 * 30 * 4;
  c.run.num_evals = 2;
  c.run.test_envs = 2;
  c.run.checkpoint_every_evals = 1;
  c.network.encoder_width = 32;
  c.network.head_width = 16;
  c.network.k = 4;
  // Stopped after iteration 2, step 40 of an episode: the env copies resume mid-episode.
  const std::string full = orthorl::testing::scratch_path("pusher_ppo_full"),
                    cut = orthorl::testing::scratch_path("pusher_ppo_cut");
  orthorl::testing::check_resume_identical(
      [&](const TrainOptions& o) { return train_ppo(c, 5, o); }, full, cut, 4 * 30 * 2);
}
