// The five MinAtar games, one file each; the registry builds them through these factories.
#pragma once

#include "envs/minatar/minatar_env.hpp"

namespace orthorl::envs {

EnvPtr make_breakout(const MinAtarOptions& opt);       // breakout.cpp
EnvPtr make_freeway(const MinAtarOptions& opt);        // freeway.cpp
EnvPtr make_asterix(const MinAtarOptions& opt);        // asterix.cpp
EnvPtr make_space_invaders(const MinAtarOptions& opt); // space_invaders.cpp
EnvPtr make_seaquest(const MinAtarOptions& opt);       // seaquest.cpp

}  // namespace orthorl::envs
