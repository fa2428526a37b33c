#include <doctest/doctest.h>

#include "rl/config.hpp"
#include "rl/dqn_config.hpp"
#include "rl/replay_buffer.hpp"

using namespace orthorl;
using namespace orthorl::rl;

TEST_CASE("presets hold exactly the paper's Classic Control DQN table") {
  for (const auto& name : dqn_preset_names()) {
    const DqnConfig c = dqn_preset(name);
    CHECK(c.total_timesteps == 500000);
    CHECK(c.num_envs == 10);
    CHECK(c.gamma == 0.99);
    CHECK(c.lr == 2.5e-4);
    CHECK(!c.lr_linear_decay);
    CHECK(c.buffer_size == 10000);
    CHECK(c.batch_size == 128);
    CHECK(c.learning_starts == 10000);
    CHECK(c.training_interval == 10);
    CHECK(c.target_update_interval == 500);
    CHECK(c.tau == 1.0);
    CHECK(c.epsilon_start == 1.0);
    CHECK(c.epsilon_final == 0.05);
    CHECK(c.epsilon_anneal_time == 250000);
    CHECK(c.encoder_width == 128);
    CHECK(c.head_hidden_layers == 0);
    CHECK(c.head_width == 64);
    CHECK(c.activation == "relu");
    CHECK(c.test_envs == 128);
    CHECK(c.num_evals == 100);
    CHECK(c.test_epsilon == 0.0);
  }
  CHECK(dqn_preset("cartpole-dqn").env == "CartPole-v1");
  CHECK(dqn_preset("acrobot-dqn").env == "Acrobot-v1");
  CHECK_THROWS_WITH_AS(dqn_preset("pong-dqn"), doctest::Contains("accepted: cartpole-dqn"),
                       std::invalid_argument);
}

TEST_CASE("overrides are checked against the preset's keys and types") {
  nlohmann::json j = DqnConfig{};
  apply_override(j, "lr=1e-3");
  apply_override(j, "k=4");
  apply_override(j, "total_timesteps=5e4");
  apply_override(j, "lr_linear_decay=true");
  apply_override(j, "projection=gaussian");
  const DqnConfig c = j.get<DqnConfig>();
  CHECK(c.lr == 1e-3);
  CHECK(c.k == 4);
  CHECK(c.total_timesteps == 50000);
  CHECK(c.lr_linear_decay);
  CHECK(c.projection == "gaussian");
  CHECK_THROWS_WITH_AS(apply_override(j, "learning_rate=1"), doctest::Contains("unknown config key 'learning_rate'"),
                       std::invalid_argument);
  CHECK_THROWS_WITH_AS(apply_override(j, "k=two"), doctest::Contains("takes an integer"),
                       std::invalid_argument);
  CHECK_THROWS_WITH_AS(apply_override(j, "k=2.5"), doctest::Contains("takes an integer"),
                       std::invalid_argument);
  CHECK_THROWS_WITH_AS(apply_override(j, "lr=fast"), doctest::Contains("finite number"),
                       std::invalid_argument);
  CHECK_THROWS_WITH_AS(apply_override(j, "lr_linear_decay=yes"), doctest::Contains("true or false"),
                       std::invalid_argument);
  CHECK_THROWS_WITH_AS(apply_override(j, "k"), doctest::Contains("key=value"), std::invalid_argument);
}

TEST_CASE("validation names the bad field and what is accepted") {
  DqnConfig c = dqn_preset("cartpole-dqn");
  c.k = 129;
  CHECK_THROWS_WITH_AS(validate(c), doctest::Contains("k = 129 with D = encoder_width = 128"),
                       std::invalid_argument);
  c = dqn_preset("cartpole-dqn");
  c.env = "Pong-v5";
  CHECK_THROWS_WITH_AS(validate(c), doctest::Contains("CartPole-v1"), std::invalid_argument);
  c = dqn_preset("cartpole-dqn");
  c.projection = "frozen";
  CHECK_THROWS_AS(validate(c), std::invalid_argument);
  c = dqn_preset("cartpole-dqn");
  c.loss = "l1";
  CHECK_THROWS_WITH_AS(validate(c), doctest::Contains("accepted: mse, huber"), std::invalid_argument);
  c = dqn_preset("cartpole-dqn");
  c.projection = "none";
  c.k = 1000;  // ignored for the baseline
  CHECK_NOTHROW(validate(c));
}

TEST_CASE("the replay buffer keeps the last capacity transitions and round-trips") {
  ReplayBuffer b(3, 2);
  for (int i = 0; i < 5; ++i) {
    const float o[2] = {float(i), 0}, n[2] = {float(i + 1), 0};
    b.add(o, i % 2, float(i), n, i == 4);
  }
  CHECK(b.size() == 3);
  Rng rng(1);
  ReplayBuffer::Batch batch;
  b.sample(200, rng, batch);
  for (int i = 0; i < 200; ++i) {
    CHECK(batch.obs[2 * i] >= 2.0f);  // 0 and 1 were overwritten
    CHECK(batch.next_obs[2 * i] == batch.obs[2 * i] + 1);
    CHECK(batch.reward[i] == batch.obs[2 * i]);
    CHECK(batch.not_terminated[i] == (batch.obs[2 * i] == 4.0f ? 0.0f : 1.0f));
  }
  ReplayBuffer c(3, 2);
  c.deserialize(b.serialize());
  CHECK(c.serialize() == b.serialize());
  ReplayBuffer wrong(4, 2);
  CHECK_THROWS_AS(wrong.deserialize(b.serialize()), std::invalid_argument);
  CHECK_THROWS_AS(c.deserialize(b.serialize().substr(0, 20)), std::invalid_argument);
}
