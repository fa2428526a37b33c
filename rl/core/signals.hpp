// Cooperative stop on SIGTERM and SIGUSR1 (what Slurm sends before a time limit, and what a
// user sends to checkpoint a run): the handler only sets a flag; the training loop polls it,
// writes a checkpoint and returns.
#pragma once

namespace orthorl::rl {

void install_stop_handlers();  // SIGTERM, SIGUSR1, SIGINT
bool stop_requested();
int stop_signal();             // the signal that asked, 0 if none
void clear_stop_request();     // for tests

}  // namespace orthorl::rl
