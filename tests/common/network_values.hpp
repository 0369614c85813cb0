// A network's parameter values, in parameters() order, for comparing networks in tests.
#pragma once

#include "drqn/rl/network.hpp"

#include <vector>

namespace drqn::test {

inline std::vector<rl::Matrix<float>> parameterValues(const rl::Network<float>& net) {
  std::vector<rl::Matrix<float>> v;
  for (const auto* p : net.parameters()) v.push_back(p->value);
  return v;
}

}  // namespace drqn::test
