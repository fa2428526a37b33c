// How the MinAtar games' states are visited into a checkpoint (Env::archive, tensor/archive.hpp),
// shared by the five games.
//
// Each game's state struct names its fields in order in one member template archive(ar) (a
// template, so that the game headers need not include the archive); the helpers here cover the
// two kinds of field the Archive has no form of its own for, a grid of flags and a fixed array of
// entities, and the step that makes a state read back pass the game's own range checks
// (set_game_state) before it is assigned.
#pragma once

#include <array>
#include <cstdint>
#include <stdexcept>
#include <string>
#include <string_view>

namespace orthorl::envs {

// A grid of flags [y][x] as H * W bytes 0/1, row by row; reading refuses any other byte.
template <typename Archive, size_t H, size_t W>
void archive_grid(Archive& ar, std::string_view name, std::array<std::array<bool, W>, H>& grid) {
  uint8_t cells[H * W];
  for (size_t i = 0; i < H * W; ++i) cells[i] = grid[i / W][i % W];
  ar(name, cells);
  for (size_t i = 0; i < H * W; ++i) {
    if (cells[i] > 1)
      ar.fail(name, "cell " + std::to_string(i) + " is " + std::to_string(cells[i]) +
                        "; expected 0 or 1");
    grid[i / W][i % W] = cells[i] == 1;
  }
}

// Each of N entities as the nested object "name/i".
template <typename Archive, typename T, size_t N>
void archive_array(Archive& ar, std::string_view name, std::array<T, N>& items) {
  for (size_t i = 0; i < N; ++i) ar(std::string(name) + "/" + std::to_string(i), items[i]);
}

// The game's state as the object "game": written as it is; read into a fresh state that the
// game's set_game_state checks and assigns, a refused field throwing RunError with its message.
template <typename Archive, typename Game, typename State>
void archive_game_state(Archive& ar, Game& game, const State& current) {
  State s = ar.reading() ? State{} : current;
  ar("game", s);
  if (!ar.reading()) return;
  try {
    game.set_game_state(s);
  } catch (const std::invalid_argument& e) {
    ar.fail("game", e.what());
  }
}

}  // namespace orthorl::envs
