#include "theory/twin_training.hpp"

#include "autograd/ops.hpp"
#include "theory/low_rank_target.hpp"

namespace orthorl::theory {

template <typename T>
Twins<T> make_twins(const TwinConfig& cfg) {
  Rng init(cfg.seed, Rng::kStreamInit), basis_rng(cfg.seed, Rng::kStreamProjection);
  Rng data_rng(cfg.seed, kStreamData);
  // Regression data: realizable targets of full rank min(m, D) on Gaussian features.
  const LowRankTarget p =
      make_low_rank_target(cfg.n, cfg.d, cfg.m, std::min(cfg.m, cfg.d), false, data_rng);
  Twins<T> tw;
  tw.phi = Tensor64::from_matrix(p.phi).template cast<T>();
  tw.y = Tensor64::from_matrix(p.y).template cast<T>();
  // The projected network: W, B, theta.
  tw.projected.encoder = nn::LinearT<T>(cfg.d, cfg.d, nn::Init::kLecunNormal, init);
  tw.projected.projection =
      cfg.basis
          ? nn::OrthoProjectionT<T>(cfg.basis->template cast<T>(), cfg.mode)
          : nn::OrthoProjectionT<T>(cfg.d, cfg.k, cfg.mode, nn::ProjectionInit::kQr, basis_rng);
  const int k = tw.projected.projection.k;
  tw.projected.head =
      nn::MLPT<T>({k, cfg.hidden, cfg.m}, nn::Activation::kTanh, nn::Init::kXavierUniform, init);
  // The direct network: C_0 = A_0 (+ offset), the same theta_0.
  tw.direct.map = nn::LinearT<T>(cfg.d, k, nn::Init::kZeros, init);
  set_affine_matrix(tw.direct.map, (tw.projected.composite().array() + cfg.c0_offset).matrix());
  tw.direct.head = tw.projected.head;
  return tw;
}

template <typename T, typename Net>
double regression_loss(Net& net, const TensorT<T>& phi, const TensorT<T>& y, Tape<T>& tape,
                       bool backward) {
  tape.clear();
  const Var loss = autograd::mse(tape, net.forward(tape, tape.leaf(phi)), tape.leaf(y));
  if (backward) {
    nn::zero_grad(nn::parameters<T>(net));
    tape.backward(loss);
  }
  return double(tape.value(loss)[0]);
}

template <typename T>
TwinTrace train_twins(const TwinConfig& cfg) {
  Twins<T> tw = make_twins<T>(cfg);
  ProjectedNetT<T>& proj = tw.projected;
  DirectNetT<T>& dir = tw.direct;
  nn::SgdT<T> sgd_proj(nn::parameters<T>(proj), cfg.lr), sgd_dir(nn::parameters<T>(dir), cfg.lr);
  Tape<T> tape, probe_tape;
  TwinTrace tr;
  tr.basis = proj.projection.basis.value.template cast<double>();
  for (int t = 0;; ++t) {
    // Where the two parameterizations stand at step t.
    const Mat a = proj.composite(), c = affine_matrix(dir.map);
    const Mat b = proj.projection.basis.value.mat().template cast<double>();
    tr.a_gap.push_back((a - c).cwiseAbs().maxCoeff());
    tr.theta_gap.push_back(max_param_gap<T>(proj.head, dir.head));
    tr.a_norm.push_back(a.norm());
    tr.c_norm.push_back(c.norm());
    tr.ortho_error.push_back(linalg::orthonormality_error<double>(b));
    if (t == cfg.steps) break;
    // The one-step prediction [A;a] - eta G (B^T B), G = dL/d[C;c] of a direct probe at [A;a].
    Mat predicted;
    if (cfg.one_step) {
      DirectNetT<T> probe{dir.map, proj.head};
      set_affine_matrix(probe.map, a);
      regression_loss<T>(probe, tw.phi, tw.y, probe_tape, true);
      Mat g(cfg.d + 1, a.cols());
      g.topRows(cfg.d) = probe.map.weight.grad.mat().template cast<double>();
      g.row(cfg.d) = probe.map.bias.grad.mat().template cast<double>();
      predicted = a - cfg.lr * g * (b.transpose() * b);
    }
    // One gradient step of the projected network, with its features' norm on the way.
    nn::zero_grad(nn::parameters<T>(proj));
    tape.clear();
    const Var h = proj.features(tape, tape.leaf(tw.phi));
    const Var loss = autograd::mse(tape, proj.head.forward(tape, h), tape.leaf(tw.y));
    tr.h_norm.push_back(double(tape.value(h).mat().rowwise().norm().mean()));
    tr.loss.push_back(double(tape.value(loss)[0]));
    tape.backward(loss);
    sgd_proj.step();
    // One gradient step of the direct network.
    regression_loss<T>(dir, tw.phi, tw.y, tape, true);
    sgd_dir.step();
    const Mat a_next = proj.composite();
    tr.a_step.push_back((a_next - a).cwiseAbs().maxCoeff());
    if (cfg.one_step) tr.one_step.push_back((a_next - predicted).cwiseAbs().maxCoeff());
  }
  // The features' norm and the loss after the last step.
  tape.clear();
  const Var h = proj.features(tape, tape.leaf(tw.phi));
  tr.h_norm.push_back(double(tape.value(h).mat().rowwise().norm().mean()));
  tr.loss.push_back(regression_loss<T>(proj, tw.phi, tw.y, tape, false));
  return tr;
}

template Twins<float> make_twins<float>(const TwinConfig&);
template Twins<double> make_twins<double>(const TwinConfig&);
template double regression_loss<double, ProjectedNetT<double>>(ProjectedNetT<double>&,
                                                               const Tensor64&, const Tensor64&,
                                                               Tape<double>&, bool);
template double regression_loss<double, DirectNetT<double>>(DirectNetT<double>&, const Tensor64&,
                                                            const Tensor64&, Tape<double>&, bool);
template TwinTrace train_twins<float>(const TwinConfig&);
template TwinTrace train_twins<double>(const TwinConfig&);

}  // namespace orthorl::theory
