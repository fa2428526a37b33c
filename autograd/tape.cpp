#include "autograd/tape.hpp"

#include <cstdio>
#include <sstream>
#include <stdexcept>

namespace orthorl::autograd {

template <typename T>
int Tape<T>::check_id(Var v) const {
  ORTHORL_CHECK(v.id >= 0 && v.id < size_, "tape: Var " + std::to_string(v.id) +
                                               " is not on this tape (it holds " +
                                               std::to_string(size_) + " nodes)");
  return v.id;
}

template <typename T>
Var Tape<T>::leaf(const TensorT<T>& value, TensorT<T>* grad, const char* name) {
  Node<T>& n = push(name, {});
  n.ext_value = &value;
  n.ext_grad = grad;
  n.requires_grad = grad != nullptr;
  return Var{size_ - 1};
}

template <typename T>
Node<T>& Tape<T>::push(const char* op, std::initializer_list<Var> inputs) {
  ORTHORL_CHECK(inputs.size() <= 3, std::string(op) + ": at most 3 inputs per node");
  bool any_grad = false;
  for (Var v : inputs) any_grad |= node(v).requires_grad;
  if (size_ == int(nodes_.size())) nodes_.emplace_back();
  Node<T>& n = nodes_[size_++];
  // Reset everything but the buffers, whose capacity is what makes steady state allocation-free.
  n.op = op;
  n.in = {-1, -1, -1};
  int k = 0;
  for (Var v : inputs) n.in[k++] = v.id;
  n.ext_value = nullptr;
  n.ext_grad = nullptr;
  n.requires_grad = any_grad;
  n.grad_unreached = false;
  n.backward = nullptr;
  n.f = {};
  n.i = {};
  return n;
}

template <typename T>
void Tape<T>::backward(Var loss) {
  ORTHORL_CHECK(value(loss).numel() == 1, "backward: the loss must be a scalar, got shape " +
                                              value(loss).shape().str() +
                                              " (pass a seed for non-scalar outputs)");
  zero_grads(loss);
  grad(loss)[0] += T(1);
  sweep(loss.id);
}

template <typename T>
void Tape<T>::backward(Var out, const TensorT<T>& seed) {
  ORTHORL_CHECK(seed.shape() == value(out).shape(), "backward: seed shape " + seed.shape().str() +
                                                        " differs from the output's " +
                                                        value(out).shape().str());
  zero_grads(out);
  bool write = false;
  auto g = grad_to_write(out, write).array();  // the seed is the first contribution
  if (write)
    g = seed.array();
  else
    g += seed.array();
  sweep(out.id);
}

template <typename T>
void Tape<T>::zero_grads(Var out) {
  ORTHORL_CHECK(node(out).requires_grad,
                "backward: the output does not depend on anything that requires grad");
  // Intermediate gradients start at zero, which grad() and grad_to_write() make true when they
  // are first reached; leaf accumulators belong to the caller.
  for (int i = 0; i <= out.id; ++i) {
    Node<T>& n = nodes_[i];
    if (n.requires_grad && !n.ext_grad) {
      n.grad.resize(n.val().shape());
      n.grad_unreached = true;
    }
  }
}

template <typename T>
void Tape<T>::sweep(int from) {
  // Creation order is topological: one reverse loop visits every node after its consumers.
  for (int i = from; i >= 0; --i) {
    Node<T>& n = nodes_[i];
    if (!n.requires_grad || n.ext_value) continue;  // leaves accumulate in place
    if (!n.backward)
      throw std::logic_error(std::string("backward: op '") + n.op + "' (node " +
                             std::to_string(i) + ", shape " + n.value.shape().str() +
                             ") requires grad but has no backward routine");
    grad(Var{i});  // a node nothing reached has dL/d output = 0
    n.backward(*this, n);
  }
}

template <typename T>
std::string Tape<T>::str() const {
  std::ostringstream os;
  os << "id  op             inputs      shape        grad\n";
  for (int i = 0; i < size_; ++i) {
    const Node<T>& n = nodes_[i];
    std::string ins;
    for (int k = 0; k < n.n_in(); ++k) ins += (k ? "," : "") + std::to_string(n.in[k]);
    char line[160];
    std::snprintf(line, sizeof line, "%-3d %-14s %-11s %-12s %s\n", i, n.op,
                  ins.empty() ? "-" : ins.c_str(), n.val().shape().str().c_str(),
                  n.requires_grad ? "yes" : "no");
    os << line;
  }
  return os.str();
}

template <typename T>
std::string Tape<T>::dot() const {
  std::ostringstream os;
  os << "digraph tape {\n  rankdir=LR;\n";
  for (int i = 0; i < size_; ++i) {
    const Node<T>& n = nodes_[i];
    os << "  n" << i << " [label=\"" << i << ": " << n.op << "\\n" << n.val().shape().str()
       << "\"" << (n.ext_value ? ", shape=box" : "") << (n.requires_grad ? "" : ", style=dashed")
       << "];\n";
    for (int k = 0; k < n.n_in(); ++k) os << "  n" << n.in[k] << " -> n" << i << ";\n";
  }
  os << "}\n";
  return os.str();
}

template class Tape<float>;
template class Tape<double>;

}  // namespace orthorl::autograd
