// orthorl: one binary, one subcommand per file in cli/ (the command itself: cli/app.cpp).
#include "cli/app.hpp"

int main(int argc, char** argv) { return orthorl::cli::run(argc, argv); }
