#include <sstream>
#include <vector>

#include "check_helpers.hpp"
#include "theory/bottleneck_net.hpp"

using namespace orthorl;
using namespace orthorl::theory;

namespace {
using Net = BottleneckNetT<double, nn::LinearT<double>>;

Net tiny_net(nn::ProjectionMode mode) {
  Rng init(1), basis(2);
  Net net;
  net.encoder = nn::LinearT<double>(3, 3, nn::Init::kLecunNormal, init);
  net.encoder.bias.value.array() = 0.25;
  net.projection = nn::OrthoProjectionT<double>(3, 2, mode, nn::ProjectionInit::kQr, basis);
  net.head = nn::LinearT<double>(2, 1, nn::Init::kXavierUniform, init);
  return net;
}

// One row of a Tape::str() listing.
struct TapeRow {
  int id = -1;
  std::string op, inputs, shape, grad;
};

std::vector<TapeRow> tape_rows(const std::string& listing) {
  std::istringstream in(listing);
  std::string line;
  std::getline(in, line);  // header
  std::vector<TapeRow> rows;
  while (std::getline(in, line)) {
    std::istringstream fields(line);
    TapeRow r;
    fields >> r.id >> r.op >> r.inputs >> r.shape >> r.grad;
    rows.push_back(r);
  }
  return rows;
}
}  // namespace

TEST_CASE("the features of the projected network are phi A + a with [A; a] = [W; b] B") {
  Net net = tiny_net(nn::ProjectionMode::kFixed);
  Rng r(3);
  linalg::Mat<double> phi(4, 3);
  for (int i = 0; i < 4; ++i)
    for (int j = 0; j < 3; ++j) phi(i, j) = r.normal();
  const Tensor64 phi_t = Tensor64::from_matrix(phi);
  Tape<double> tape;
  const linalg::Mat<double> h = tape.value(net.features(tape, tape.leaf(phi_t))).mat();
  const linalg::Mat<double> a = net.composite();
  REQUIRE(a.rows() == 4);
  const linalg::Mat<double> want = (phi * a.topRows(3)).rowwise() + a.row(3);
  CHECK((h - want).cwiseAbs().maxCoeff() < 1e-14);
  // affine_matrix and set_affine_matrix round-trip.
  nn::LinearT<double> copy = net.encoder;
  copy.weight.value.zero();
  copy.bias.value.zero();
  set_affine_matrix(copy, affine_matrix(net.encoder));
  CHECK(max_param_gap<double>(copy, net.encoder) == 0);
}

TEST_CASE("the tape shows W's gradient reaching it through the matmul with a fixed B") {
  Net net = tiny_net(nn::ProjectionMode::kFixed);
  const Tensor64 phi(Shape{2, 3}, 0.5);
  Tape<double> tape;
  net.forward(tape, tape.leaf(phi, nullptr, "phi"));
  const std::string listing = tape.str();
  INFO(listing);
  // B is a leaf without gradient; the matmul z B that reads it requires grad (through z), and
  // so does W, whose gradient arrives through that matmul's backward: dz = dh B^T.
  const std::vector<TapeRow> rows = tape_rows(listing);
  int b_id = -1, weights_with_grad = 0, b_matmuls = 0;
  for (const TapeRow& r : rows) {
    if (r.op == "B") {
      b_id = r.id;
      CHECK(r.grad == "no");
      CHECK(r.shape == "(3,2)");
    }
    if (r.op == "weight" && r.grad == "yes") ++weights_with_grad;
  }
  REQUIRE(b_id >= 0);
  for (const TapeRow& r : rows)
    if (r.op == "matmul" && r.inputs.find("," + std::to_string(b_id)) != std::string::npos) {
      ++b_matmuls;
      CHECK(r.grad == "yes");
      CHECK(r.shape == "(2,2)");
    }
  CHECK(b_matmuls == 1);
  CHECK(weights_with_grad == 2);  // the encoder's W and the head's
}
