// The humanoid-ppo preset (rl/agents/ppo_config.cpp, ppo_humanoid_defaults): the paper's Table
// "Brax MuJoCo (PPO) hyperparameters", Humanoid's column, and the scaled run.
#include <doctest/doctest.h>

#include "rl/agents/ppo_config.hpp"
#include "rl/experiments/presets.hpp"

using namespace orthorl::rl;

TEST_CASE("the humanoid-ppo preset has the table's Humanoid column and the paper's k = 18") {
  const Preset& p = find_preset("humanoid-ppo");
  CHECK(p.agent == "ppo");
  CHECK(p.config.at("env") == "Humanoid-v4");
  // The column's own values.
  CHECK(p.config.at("num_steps") == 10);
  CHECK(p.config.at("gamma") == 0.97);
  CHECK(p.config.at("reward_scaling") == 0.1);
  CHECK(p.config.at("k") == 18);
  // The values it shares with the other columns.
  CHECK(p.config.at("update_epochs") == 8);
  CHECK(p.config.at("num_minibatches") == 32);
  CHECK(p.config.at("gae_lambda") == 0.95);
  CHECK(p.config.at("clip_coef") == 0.3);
  CHECK(p.config.at("ent_coef") == 1e-3);
  CHECK(p.config.at("lr") == 3e-4);
  CHECK(p.config.at("anneal_lr") == true);
  CHECK(p.config.at("norm_obs") == true);
  CHECK(p.config.at("activation") == "tanh");
  CHECK(p.config.at("encoder_width") == 256);
  CHECK(p.config.at("head_width") == 128);
  CHECK(p.config.at("head_hidden_layers") == 2);
  // Scaled: 128 envs x 10 steps in 32 minibatches of 40 rows, 1M steps.
  CHECK(p.config.at("num_envs") == 128);
  CHECK(p.config.at("total_timesteps") == 1'000'000);
  CHECK(resolve_config({"humanoid-ppo", "", {}}).agent == "ppo");
  // The HalfCheetah presets are unchanged by it.
  CHECK(find_preset("halfcheetah-ppo").config.at("num_steps") == 20);
  CHECK(find_preset("halfcheetah-ppo").config.at("k") == 14);
}
