// Modules and optimizers as fields of a checkpoint Archive (tensor/archive.hpp, the one format
// every checkpointed object is written in).
//   archive_params(ar, module)  every parameter's value under its for_each_param name
//                               ("encoder.0.weight"); on reading, names and shapes must match
//                               the module exactly, so a checkpoint of another architecture is
//                               refused naming the first difference
//   AdamT::archive(ar)          the step count and each trainable parameter's moments
#pragma once

#include <string>

#include "nn/param.hpp"
#include "tensor/archive.hpp"

namespace orthorl::nn {

template <typename T, typename Module>
void archive_params(Archive& ar, Module& m) {
  m.for_each_param("", [&](const std::string& name, ParamT<T>& p) { ar(name, p.value); });
}

}  // namespace orthorl::nn
