// The checkpoint of a classic control env (Env::archive, tensor/archive.hpp): its id, random
// stream, float64 state, step count and episode flags as named fields. Reading checks them all
// (the id, a stream that is not all zero, a finite state of the env's size, a step count inside
// the time limit, flags that agree with it) and assigns nothing unless every check passes.
#pragma once

#include <span>
#include <string>

#include "tensor/rng.hpp"

namespace orthorl {
class Archive;
}  // namespace orthorl

namespace orthorl::envs {

// The env's fields, by reference.
struct ClassicFields {
  std::string id;
  int max_steps;                             // the time limit
  std::span<const char* const> state_names;  // one per state variable
  Rng& rng;
  std::span<double> state;
  int& t;
  bool& started;
  bool& ended;
};

void archive_classic(Archive& ar, const ClassicFields& f);

}  // namespace orthorl::envs
