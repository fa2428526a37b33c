#include <doctest/doctest.h>

#include <filesystem>

#include "tensor/atomic_file.hpp"
#include "tests/scratch.hpp"

using namespace orthorl;

TEST_CASE("an atomic write replaces the file whole and leaves no temporary behind") {
  const std::string path = orthorl::testing::scratch_path("atomic.txt");
  atomic_write_file(path, "first");
  atomic_write_file(path, "second, longer");
  CHECK(read_file(path) == "second, longer");
  for (const auto& e : std::filesystem::directory_iterator(orthorl::testing::scratch_root()))
    CHECK(e.path().string().find("atomic.txt.tmp") == std::string::npos);
  std::filesystem::remove(path);
  CHECK_THROWS_WITH_AS(read_file(path), doctest::Contains(path.c_str()), std::invalid_argument);
}
