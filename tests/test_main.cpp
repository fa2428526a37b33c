#define DOCTEST_CONFIG_IMPLEMENT
#include <doctest/doctest.h>

#include <filesystem>

#include "tests/scratch.hpp"

int main(int argc, char** argv) {
  const int status = doctest::Context(argc, argv).run();
  if (status == 0) {
    std::error_code ignored;
    std::filesystem::remove_all(orthorl::testing::scratch_root(), ignored);
  }
  return status;
}
