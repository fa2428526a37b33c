#include <doctest/doctest.h>

#include <cstring>

#include "tensor/archive.hpp"
#include "tensor/rng.hpp"

using namespace orthorl;

namespace {

// An object of every field kind.
struct Sample {
  int32_t count = 3;
  double rate = 0.25;
  bool flag = true;
  uint8_t small = 7;
  std::string name = "cartpole";
  std::vector<float> values = {1.5f, -2.0f};
  Tensor weights = Tensor(Shape{2, 3}, 0.5f);
  Rng rng = Rng(11);

  void archive(Archive& ar) {
    ar("count", count)("rate", rate)("flag", flag)("small", small)("name", name);
    ar("values", values)("weights", weights)("rng", rng);
  }
};

std::string bytes_of(Sample& s) {
  Archive ar = Archive::writer();
  ar("sample", s);
  return ar.bytes();
}

}  // namespace

TEST_CASE("an object written and read by one visitor round-trips bit for bit") {
  Sample a;
  a.count = -5;
  a.values.push_back(9.0f);
  a.weights[4] = 3.0f;
  a.rng.next();
  const std::string bytes = bytes_of(a);
  Sample b;
  b.count = 0;
  b.name.clear();
  b.values.clear();
  b.rng = Rng(99);
  Archive in = Archive::reader(bytes, "test");
  in("sample", b);
  in.expect_end();
  CHECK(b.count == -5);
  CHECK(b.values.size() == 3);
  CHECK(b.weights[4] == 3.0f);
  CHECK(b.name == "cartpole");
  CHECK(b.rng.next() == a.rng.next());
  CHECK(bytes_of(b) == bytes_of(a));
  // Field paths name the nesting.
  const auto entries = Archive::reader(bytes, "test").entries();
  REQUIRE(entries.size() == 10);
  CHECK(entries[0].first == "sample/count");
  CHECK(entries.back().first == "sample/rng/has_spare");
}

TEST_CASE("a truncated archive, a flipped byte and another version are refused by name") {
  Sample a;
  const std::string bytes = bytes_of(a);
  CHECK_THROWS_WITH_AS(Archive::reader(bytes.substr(0, bytes.size() - 9), "ck"),
                       doctest::Contains("ck: truncated"), RunError);
  for (size_t i : {size_t(30), bytes.size() / 2, bytes.size() - 1}) {
    std::string flipped = bytes;
    flipped[i] ^= 0x10;
    CHECK_THROWS_WITH_AS(Archive::reader(flipped, "ck"), doctest::Contains("ck: "), RunError);
  }
  std::string other = bytes;
  const uint32_t version = Archive::kVersion + 1;
  std::memcpy(other.data() + 8, &version, sizeof version);
  CHECK_THROWS_WITH_AS(Archive::reader(other, "ck"), doctest::Contains("format version"),
                       RunError);
  CHECK_THROWS_WITH_AS(Archive::reader("not a checkpoint at all", "ck"),
                       doctest::Contains("not an orthorl checkpoint"), RunError);
  CHECK_THROWS_WITH_AS(Archive::load("/nonexistent/state.ckpt"),
                       doctest::Contains("/nonexistent/state.ckpt"), RunError);
}

TEST_CASE("a reader that expects other fields or shapes fails naming the field") {
  Sample a;
  const std::string bytes = bytes_of(a);
  Archive in = Archive::reader(bytes, "ck");
  int32_t count = 0;
  CHECK_THROWS_WITH_AS(in("other", count), doctest::Contains("found field 'sample/count'"),
                       RunError);
  Sample b;
  b.weights = Tensor(Shape{3, 2});
  Archive again = Archive::reader(bytes, "ck");
  CHECK_THROWS_WITH_AS(again("sample", b),
                       doctest::Contains("field 'sample/weights': stored shape (2,3)"), RunError);
  Archive partial = Archive::reader(bytes, "ck");
  partial("sample/count", count);
  CHECK_THROWS_WITH_AS(partial.expect_end(), doctest::Contains("left after the last field"),
                       RunError);
  double wrong_type = 0;
  Archive typed = Archive::reader(bytes, "ck");
  CHECK_THROWS_WITH_AS(typed("sample/count", wrong_type), doctest::Contains("expected kind"),
                       RunError);
}

TEST_CASE("an empty vector field round-trips (its data() may be null)") {
  // MuJoCo's act is empty for a model without stateful actuators; the sanitizer build catches
  // a memcpy from or to a null pointer.
  std::vector<double> empty, read_back;
  Archive w = Archive::writer();
  w("act", empty)("after", 2.5);
  Archive r = Archive::reader(w.bytes(), "test");
  double after = 0;
  r("act", read_back)("after", after);
  r.expect_end();
  CHECK(read_back.empty());
  CHECK(after == 2.5);
}
