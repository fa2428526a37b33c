// DQN's config: every field with the default of the paper's Table "Classic Control DQN
// hyperparameters" (Appendix A), which follows purejaxrl's dqn.py.
#pragma once

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

namespace orthorl::rl {

struct DqnConfig {
  std::string env = "CartPole-v1";    // environment id (envs/registry.hpp)
  int64_t total_timesteps = 500000;   // env steps over all training envs
  int num_envs = 10;                  // training envs in the vector env
  double gamma = 0.99;                // discount
  double lr = 2.5e-4;                 // Adam learning rate
  bool lr_linear_decay = false;       // decay lr linearly to 0 over training
  int buffer_size = 10000;            // replay capacity (transitions)
  int batch_size = 128;               // transitions per gradient step
  int64_t learning_starts = 10000;    // env steps before the first gradient step
  int training_interval = 10;         // env steps between gradient steps (one per vector step)
  int64_t target_update_interval = 500;  // env steps between target updates
  double tau = 1.0;                   // Polyak factor of the target update (1 = hard copy)
  double epsilon_start = 1.0;         // epsilon-greedy at step 0
  double epsilon_final = 0.05;        // after the anneal
  int64_t epsilon_anneal_time = 250000;  // env steps of the linear anneal
  int encoder_layers = 2;             // Linear+ReLU layers of the encoder ("Encoder type: Linear")
  int encoder_width = 128;            // D, the encoder feature dim (and its last dim)
  int head_hidden_layers = 0;         // Q-head hidden layers
  int head_width = 64;                // Q-head hidden width (unused with 0 hidden layers)
  std::string activation = "relu";    // relu or tanh
  std::string init = "lecun_normal";  // kernel init (Flax's default; biases zero)
  std::string projection = "fixed";   // none, fixed, trainable or gaussian
  int k = 2;                          // bottleneck dimension (ignored for none: k = D)
  std::string projection_init = "qr"; // qr, svd or polar
  bool projection_layer_norm = false; // LayerNorm after the projection (PQN's choice)
  std::string loss = "mse";           // mse (purejaxrl) or huber
  double max_grad_norm = 0;           // global-norm clip; 0 = off (purejaxrl: off)
  int test_envs = 128;                // evaluation episodes per evaluation, run in parallel
  int num_evals = 100;                // evaluations over training
  double test_epsilon = 0.0;          // epsilon during evaluation
  int checkpoint_every_evals = 10;    // write checkpoint/ every this many evaluations
  int threads = 1;                    // threads that step the vector env (ThreadTeam)
  std::string env_options = "";       // env options, "key=value;key=value" (MinAtar)
};

NLOHMANN_DEFINE_TYPE_NON_INTRUSIVE_WITH_DEFAULT(DqnConfig, env, total_timesteps, num_envs, gamma,
                                                lr, lr_linear_decay, buffer_size, batch_size,
                                                learning_starts, training_interval,
                                                target_update_interval, tau, epsilon_start,
                                                epsilon_final, epsilon_anneal_time,
                                                encoder_layers, encoder_width,
                                                head_hidden_layers, head_width, activation, init,
                                                projection, k, projection_init,
                                                projection_layer_norm, loss, max_grad_norm,
                                                test_envs, num_evals, test_epsilon,
                                                checkpoint_every_evals, threads, env_options)

// Presets: "cartpole-dqn" and "acrobot-dqn" hold exactly the table's values.
std::vector<std::string> dqn_preset_names();
DqnConfig dqn_preset(const std::string& name);  // throws listing the known presets
// Checks every field's range and names (env id, projection, k <= D, ...); throws
// std::invalid_argument naming the field, its value and what is accepted.
void validate(const DqnConfig& c);

}  // namespace orthorl::rl
