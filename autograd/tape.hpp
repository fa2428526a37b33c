// Tape: a flat, explicit record of one forward pass, and the reverse loop that differentiates it.
//
// Nodes live in creation order, which is already a topological order, so backward() is one
// loop from the loss down to the first node: no recursion, no shared_ptr graph, no global
// tape. A Var is the index of a node. Parameters live outside the tape: a leaf node refers to
// the caller's value and, for a trainable parameter, to its gradient accumulator, so the
// backward pass accumulates straight into the parameter's gradient (the caller zeroes it).
// clear() forgets the nodes but keeps their buffers, so that once a training step has run once,
// the next identical step reuses every tensor and allocates nothing on the heap.
#pragma once

#include <array>
#include <deque>
#include <string>
#include <vector>

#include "tensor/tensor.hpp"

namespace orthorl::autograd {

// A handle to a node of a tape: its index in creation order.
struct Var {
  int id = -1;
};

template <typename T>
class Tape;

template <typename T>
struct Node;

// An op's backward routine: reads n.grad (dL/d output) and accumulates into its inputs' grads.
template <typename T>
using BackwardFn = void (*)(Tape<T>& t, Node<T>& n);

template <typename T>
struct Node {
  const char* op = "";                  // the op's name, for prints and error messages
  std::array<int, 3> in{-1, -1, -1};    // input node ids
  TensorT<T> value;                     // the output (unused when ext_value is set)
  TensorT<T> grad;                      // dL/d output (unused when ext_grad is set)
  TensorT<T> aux;                       // op-specific saved data (im2col patches, statistics)
  TensorT<T> scratch;                   // op-specific backward workspace, kept between steps
  std::vector<int> index;               // op-specific indices (argmax, gather)
  const TensorT<T>* ext_value = nullptr;  // leaf: the caller's value
  TensorT<T>* ext_grad = nullptr;         // leaf: the caller's gradient accumulator
  bool requires_grad = false;
  bool grad_unreached = false;  // no contribution has reached grad yet: it reads as zero
  BackwardFn<T> backward = nullptr;
  std::array<double, 2> f{};  // op attributes: scalars (clamp bounds, eps, ...)
  std::array<int, 8> i{};     // op attributes: integers (axis, stride, padding, ...)

  const TensorT<T>& val() const { return ext_value ? *ext_value : value; }
  int n_in() const { return (in[0] >= 0) + (in[1] >= 0) + (in[2] >= 0); }
};

template <typename T>
class Tape {
 public:
  // A leaf that refers to `value` (which must outlive the tape's use of it). With a gradient
  // accumulator the leaf requires grad and backward() adds dL/d value into *grad.
  Var leaf(const TensorT<T>& value, TensorT<T>* grad = nullptr, const char* name = "leaf");
  // A temporary would be destroyed while the tape still points at it: refused at compile time.
  Var leaf(const TensorT<T>&& value, TensorT<T>* grad = nullptr,
           const char* name = "leaf") = delete;

  // Start a node for an op with the given inputs; the op fills value (and aux) and, when the
  // node requires grad, sets backward. Returns the new node; references stay valid.
  Node<T>& push(const char* op, std::initializer_list<Var> inputs);

  const TensorT<T>& value(Var v) const { return node(v).val(); }
  // dL/dv: the leaf's accumulator, or the node's own buffer (zeroed here if nothing reached it).
  TensorT<T>& grad(Var v) {
    Node<T>& n = node(v);
    if (n.ext_grad) return *n.ext_grad;
    if (n.grad_unreached) {
      n.grad.zero();
      n.grad_unreached = false;
    }
    return n.grad;
  }
  // For a backward that can write its contribution to dL/dv instead of adding it (a product
  // with GEMM's accumulate flag): the buffer, and write = true when nothing has reached it yet,
  // in which case the op must write every element (the buffer then holds stale values, not
  // zeros). Writing spares backward() a pass that zeroes the buffer and the op a read of it: the
  // large activations' gradients. Every other op adds with += into grad().
  TensorT<T>& grad_to_write(Var v, bool& write) {
    Node<T>& n = node(v);
    write = !n.ext_grad && n.grad_unreached;
    n.grad_unreached = false;
    return n.ext_grad ? *n.ext_grad : n.grad;
  }
  bool requires_grad(Var v) const { return node(v).requires_grad; }
  Node<T>& node(Var v) { return nodes_[check_id(v)]; }
  const Node<T>& node(Var v) const { return nodes_[check_id(v)]; }
  const std::vector<int>& indices(Var v) const { return node(v).index; }

  // Reverse-mode sweep from a scalar loss (seed 1).
  void backward(Var loss);
  // Reverse-mode sweep from any output with a given seed dL/d output (a vector-Jacobian product).
  void backward(Var out, const TensorT<T>& seed);

  // Forget the nodes, keep their memory.
  void clear() { size_ = 0; }
  int size() const { return size_; }

  // A readable listing: id, op, input ids, shape, requires_grad; and the same as Graphviz dot.
  std::string str() const;
  std::string dot() const;

 private:
  int check_id(Var v) const;
  void zero_grads(Var out);
  void sweep(int from);

  std::deque<Node<T>> nodes_;  // deque: growing never moves existing nodes
  int size_ = 0;
};

}  // namespace orthorl::autograd
