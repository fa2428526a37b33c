#include <doctest/doctest.h>

#include <filesystem>
#include <set>

#include "rl/agents/dqn_config.hpp"
#include "rl/core/overrides.hpp"
#include "rl/experiments/presets.hpp"
#include "tensor/atomic_file.hpp"
#include "tests/scratch.hpp"

using namespace orthorl;
using namespace orthorl::rl;

namespace {
std::string temp_file(const std::string& name, const std::string& text) {
  const std::string p = orthorl::testing::scratch_path("config_" + name);
  atomic_write_file(p, text);
  return p;
}
}  // namespace

TEST_CASE("presets hold exactly the paper's Classic Control DQN table") {
  for (const char* name : {"cartpole-dqn", "acrobot-dqn"}) {
    const Preset& p = find_preset(name);
    CHECK(p.agent == "dqn");
    const DqnExperiment c = DqnExperiment::from_json(p.config);
    CHECK(c.run.total_timesteps == 500000);
    CHECK(c.run.num_envs == 10);
    CHECK(c.algo.gamma == 0.99);
    CHECK(c.algo.lr == 2.5e-4);
    CHECK(!c.algo.lr_linear_decay);
    CHECK(c.algo.buffer_size == 10000);
    CHECK(c.algo.batch_size == 128);
    CHECK(schedule(c).learning_starts == 10000);
    CHECK(c.algo.training_interval == 10);
    CHECK(c.algo.target_update_interval == 500);
    CHECK(c.algo.tau == 1.0);
    CHECK(c.algo.epsilon_start == 1.0);
    CHECK(c.algo.epsilon_final == 0.05);
    CHECK(schedule(c).epsilon_anneal_time == 250000);
    CHECK(c.algo.loss == TdLoss::kMse);
    CHECK(c.network.encoder_width == 128);
    CHECK(c.network.head_hidden_layers == 0);
    CHECK(c.network.head_width == 64);
    CHECK(c.network.activation == nn::Activation::kReLU);
    CHECK(c.network.projection == nn::ProjectionMode::kFixed);
    CHECK(c.run.test_envs == 128);
    CHECK(c.run.num_evals == 100);
    CHECK(c.run.test_epsilon == 0.0);
  }
  CHECK(find_preset("cartpole-dqn").config.at("env") == "CartPole-v1");
  CHECK(find_preset("acrobot-dqn").config.at("env") == "Acrobot-v1");
  CHECK_THROWS_WITH_AS(find_preset("pong-dqn"), doctest::Contains("accepted: cartpole-dqn"),
                       InputError);
}

TEST_CASE("the schedules scale with total_timesteps unless set in env steps") {
  DqnExperiment c;
  c.run.total_timesteps = 100000;
  CHECK(schedule(c).learning_starts == 2000);
  CHECK(schedule(c).epsilon_anneal_time == 50000);
  c.run.total_timesteps = 1;  // the anneal takes at least one step
  CHECK(schedule(c).learning_starts == 0);
  CHECK(schedule(c).epsilon_anneal_time == 1);
  c.run.total_timesteps = 100000;
  c.algo.learning_starts = 0;
  c.algo.epsilon_anneal_time = 12345;
  CHECK(schedule(c).learning_starts == 0);
  CHECK(schedule(c).epsilon_anneal_time == 12345);
  c.algo.epsilon_anneal_time = 0;
  CHECK_THROWS_WITH_AS(validate(c), doctest::Contains("-1 to follow epsilon_anneal_fraction"),
                       InputError);
  c.algo.epsilon_anneal_time = -1;
  c.algo.learning_starts_fraction = 1.5;
  CHECK_THROWS_WITH_AS(validate(c), doctest::Contains("learning_starts_fraction must be in [0, 1]"),
                       InputError);
}

TEST_CASE("a config that can never learn is named, and the paper's is not") {
  DqnExperiment c;
  CHECK(learning_warnings(c).empty());
  c.run.total_timesteps = 100;  // learning would start at step 2, but a batch needs 128
  auto w = learning_warnings(c);
  REQUIRE(w.size() == 2);
  CHECK(w[0].find("never learns: batch_size = 128") != std::string::npos);
  CHECK(w[1].find("buffer_size = 10000") != std::string::npos);
  c.run.total_timesteps = 20000;
  c.algo.learning_starts = 20000;
  c.algo.buffer_size = 20000;
  w = learning_warnings(c);
  REQUIRE(w.size() == 1);
  CHECK(w[0].find("learning_starts = 20000 is at or after its last step") != std::string::npos);
}

TEST_CASE("the flat JSON form keeps every key name of earlier config.json files") {
  const nlohmann::json j = DqnExperiment{}.to_json();
  for (const char* key :
       {"env", "total_timesteps", "num_envs", "gamma", "lr", "lr_linear_decay", "buffer_size",
        "batch_size", "learning_starts", "training_interval", "target_update_interval", "tau",
        "epsilon_start", "epsilon_final", "epsilon_anneal_time", "encoder_layers",
        "learning_starts_fraction", "epsilon_anneal_fraction",
        "encoder_width", "conv_filters", "conv_kernel", "head_hidden_layers", "head_width",
        "activation", "init", "projection",
        "k", "projection_init", "projection_layer_norm", "loss", "max_grad_norm", "test_envs",
        "num_evals", "test_epsilon", "checkpoint_every_evals", "threads", "env_options",
        "encoder_layer_norm"}) {
    CAPTURE(key);
    CHECK(j.contains(key));
  }
  CHECK(j.size() == 38);
  CHECK(j.at("init") == "lecun_normal");
  CHECK(DqnExperiment::from_json(j).to_json() == j);
}

TEST_CASE("every key has one description and a source, from the config structs themselves") {
  const nlohmann::json j = DqnExperiment{}.to_json();
  const std::vector<KeyDoc> docs = DqnExperiment::key_docs();
  CHECK(docs.size() == j.size());
  std::set<std::string> named;
  for (const KeyDoc& d : docs) {
    CAPTURE(d.name);
    CHECK(j.contains(d.name));
    CHECK(named.insert(d.name).second);
    CHECK(d.doc.size() >= 5);
    CHECK(!to_string(d.source).empty());
  }
  CHECK(find_agent("dqn").keys().size() == docs.size());
}

TEST_CASE("overrides are checked against the preset's keys and types") {
  nlohmann::json j = DqnExperiment{}.to_json();
  apply_override(j, "lr=1e-3");
  apply_override(j, "k=4");
  apply_override(j, "total_timesteps=5e4");
  apply_override(j, "lr_linear_decay=true");
  apply_override(j, "projection=gaussian");
  const DqnExperiment c = DqnExperiment::from_json(j);
  CHECK(c.algo.lr == 1e-3);
  CHECK(c.network.k == 4);
  CHECK(c.run.total_timesteps == 50000);
  CHECK(c.algo.lr_linear_decay);
  CHECK(c.network.projection == nn::ProjectionMode::kGaussian);
  CHECK_THROWS_WITH_AS(apply_override(j, "learning_rate=1"),
                       doctest::Contains("unknown config key 'learning_rate'"), InputError);
  CHECK_THROWS_WITH_AS(apply_override(j, "k=two"), doctest::Contains("takes an integer"),
                       InputError);
  CHECK_THROWS_WITH_AS(apply_override(j, "k=2.5"), doctest::Contains("takes an integer"),
                       InputError);
  CHECK_THROWS_WITH_AS(apply_override(j, "lr=fast"), doctest::Contains("finite number"),
                       InputError);
  CHECK_THROWS_WITH_AS(apply_override(j, "lr_linear_decay=yes"),
                       doctest::Contains("true or false"), InputError);
  CHECK_THROWS_WITH_AS(apply_override(j, "k"), doctest::Contains("key=value"), InputError);
}

TEST_CASE("enums are parsed once at the edge and an unknown name lists the accepted ones") {
  nlohmann::json j = DqnExperiment{}.to_json();
  j["projection"] = "frozen";
  CHECK_THROWS_WITH_AS(DqnExperiment::from_json(j),
                       doctest::Contains("accepted: none, fixed, trainable, gaussian"), InputError);
  j = DqnExperiment{}.to_json();
  j["loss"] = "l1";
  CHECK_THROWS_WITH_AS(DqnExperiment::from_json(j), doctest::Contains("accepted: mse, huber"),
                       InputError);
  j = DqnExperiment{}.to_json();
  j["k"] = "two";
  CHECK_THROWS_AS(DqnExperiment::from_json(j), InputError);
  j = DqnExperiment{}.to_json();
  j["learning_rate"] = 1;
  CHECK_THROWS_WITH_AS(DqnExperiment::from_json(j), doctest::Contains("'learning_rate'"),
                       InputError);
}

TEST_CASE("validation names the bad field and what is accepted") {
  DqnExperiment c;
  c.network.k = 129;
  CHECK_THROWS_WITH_AS(validate(c), doctest::Contains("k = 129 with D = encoder_width = 128"),
                       InputError);
  c = DqnExperiment{};
  c.run.env = "Pong-v5";
  CHECK_THROWS_WITH_AS(validate(c), doctest::Contains("CartPole-v1"), std::invalid_argument);
  c = DqnExperiment{};
  c.run.total_timesteps = 0;
  CHECK_THROWS_WITH_AS(validate(c), doctest::Contains("total_timesteps must be >= 1"), InputError);
  c = DqnExperiment{};
  c.network.projection = nn::ProjectionMode::kNone;
  c.network.k = 5;
  CHECK_THROWS_WITH_AS(validate(c), doctest::Contains("the baseline has no bottleneck"),
                       InputError);
  c.network.k = 128;
  CHECK_NOTHROW(validate(c));
  c = DqnExperiment{};
  c.network.projection = nn::ProjectionMode::kGaussian;
  c.network.projection_init = nn::ProjectionInit::kSvd;
  CHECK_THROWS_WITH_AS(validate(c), doctest::Contains("has no effect with projection gaussian"),
                       InputError);
}

TEST_CASE("resolving: the baseline records k = D, and an explicit other k is refused") {
  ResolvedConfig r = resolve_config({"cartpole-dqn", "", {"projection=none"}});
  CHECK(r.agent == "dqn");
  CHECK(r.config.at("k") == 128);
  CHECK(r.config.at("projection") == "none");
  CHECK_THROWS_WITH_AS(resolve_config({"cartpole-dqn", "", {"projection=none", "k=5"}}),
                       doctest::Contains("baseline has no bottleneck"), InputError);
  r = resolve_config({"acrobot-dqn", "", {"k=3", "lr=1e-3"}});
  CHECK(r.config.at("env") == "Acrobot-v1");
  CHECK(r.config.at("k") == 3);
  CHECK(!r.seed.has_value());
}

TEST_CASE("resolving: a run's config.json reruns it, and a JSON object of overrides applies") {
  const ResolvedConfig base = resolve_config({"acrobot-dqn", "", {"k=4"}});
  const nlohmann::json run = {{"algorithm", "dqn"}, {"seed", 7}, {"config", base.config},
                              {"build", {{"git_commit", "x"}}}};
  const std::string run_file = temp_file("run.json", run.dump());
  ResolvedConfig r = resolve_config({"", run_file, {}});
  CHECK(r.config == base.config);
  CHECK(r.seed == 7u);
  CHECK_THROWS_WITH_AS(resolve_config({"cartpole-dqn", run_file, {}}),
                       doctest::Contains("drop --preset"), InputError);
  const std::string overrides = temp_file("over.json", R"({"lr": 0.001, "k": 3, "loss": "huber"})");
  r = resolve_config({"cartpole-dqn", overrides, {"k=5"}});
  CHECK(r.config.at("lr") == 0.001);
  CHECK(r.config.at("loss") == "huber");
  CHECK(r.config.at("k") == 5);  // the command line comes after the file
  CHECK_THROWS_WITH_AS(resolve_config({"", temp_file("bad.json", R"({"lr": )"), {}}),
                       doctest::Contains("not valid JSON"), InputError);
  CHECK_THROWS_WITH_AS(resolve_config({"", temp_file("unknown.json", R"({"alpha": 1})"), {}}),
                       doctest::Contains("unknown config key 'alpha'"), InputError);
  CHECK_THROWS_WITH_AS(resolve_config({"", "/nonexistent/orthorl.json", {}}),
                       doctest::Contains("/nonexistent/orthorl.json"), InputError);
}

TEST_CASE("register_agent refuses a name already taken and a preset of another agent") {
  const size_t n = presets().size();
  const AgentEntry copy = find_agent("dqn");
  CHECK_THROWS_WITH_AS(register_agent(copy, {}), "register_agent: agent 'dqn' exists",
                       std::logic_error);
  AgentEntry other = copy;
  other.name = "other";
  CHECK_THROWS_WITH_AS(register_agent(other, {find_preset("cartpole-dqn")}),
                       "register_agent: preset 'cartpole-dqn' names agent 'dqn', not 'other'",
                       std::logic_error);
  Preset taken = find_preset("cartpole-dqn");
  taken.agent = "other";
  CHECK_THROWS_WITH_AS(register_agent(other, {taken}),
                       "register_agent: preset 'cartpole-dqn' exists", std::logic_error);
  // Nothing was added: "other" is still unknown, the presets are as they were.
  CHECK_THROWS_AS(find_agent("other"), InputError);
  CHECK(presets().size() == n);
}
