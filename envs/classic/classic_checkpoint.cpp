#include "envs/classic/classic_checkpoint.hpp"

#include <algorithm>
#include <cmath>
#include <vector>

#include "envs/env.hpp"
#include "tensor/archive.hpp"

namespace orthorl::envs {

void archive_classic(Archive& ar, const ClassicFields& f) {
  // Copies of the fields: reading assigns them only after every check.
  archive_constant(ar, "id", f.id);
  Rng rng = f.rng;
  std::vector<double> state(f.state.begin(), f.state.end());
  int t = f.t;
  bool started = f.started, ended = f.ended;
  ar("rng", rng)("state", state)("t", t)("started", started)("ended", ended);
  if (!ar.reading()) return;

  // The stream, the state, then the step count and flags.
  const Rng::State r = rng.state();
  if (std::all_of(std::begin(r.s), std::end(r.s), [](uint64_t v) { return v == 0; }))
    ar.fail("rng", "the stream state is all zero");
  if (state.size() != f.state.size())
    ar.fail("state", std::to_string(state.size()) + " values stored; " + f.id + " has " +
                         std::to_string(f.state.size()));
  for (size_t i = 0; i < state.size(); ++i)
    if (!std::isfinite(state[i]))
      ar.fail("state", std::string(f.state_names[i]) + " = " + std::to_string(state[i]) +
                           "; a state is finite");
  if (t < 0 || t > f.max_steps)
    ar.fail("t",
            "step " + std::to_string(t) + " is outside [0, " + std::to_string(f.max_steps) + "]");
  if (!started && (t != 0 || ended))
    ar.fail("started", "an env never reset has taken no step and has not ended");
  if (t == f.max_steps && !ended)
    ar.fail("ended", "step " + std::to_string(t) + " is the time limit: the episode has ended");

  f.rng = rng;
  std::copy(state.begin(), state.end(), f.state.begin());
  f.t = t;
  f.started = started;
  f.ended = ended;
}

}  // namespace orthorl::envs
