/// @file checkpoint_detail.hpp  Checkpoint pieces the DQN and PPO agents share (internal):
/// the optimizer's state as "optimizer.*" tensors and the generator state as text.
#pragma once

#include "drqn/rl/optim.hpp"
#include "drqn/rl/serialize.hpp"
#include "drqn/rl/tensor.hpp"

#include <array>
#include <cstdint>
#include <sstream>
#include <string>
#include <vector>

namespace drqn::rl::detail {

inline void appendOptimizerState(const Optimizer& opt, const std::vector<Parameter<float>*>& params,
                                 std::vector<TensorRecord>& out) {
  for (auto& t : opt.state(params)) out.push_back(toTensor("optimizer." + t.name, t.value));
}

inline void loadOptimizerState(const Container& c, Optimizer& opt, const std::vector<Parameter<float>*>& params,
                               std::int64_t steps) {
  std::vector<Optimizer::NamedTensor> st;
  for (const auto& t : c.tensors)
    if (t.name.rfind("optimizer.", 0) == 0)
      st.push_back({t.name.substr(10), fromTensor(t, static_cast<Eigen::Index>(t.shape.at(0)),
                                                  static_cast<Eigen::Index>(t.shape.at(1)))});
  opt.setState(params, st, steps);
}

/// "s0,s1,s2,s3", the metadata form of Rng::state().
inline std::string rngText(const Rng& rng) {
  const auto rs = rng.state();
  std::ostringstream o;
  o << rs[0] << "," << rs[1] << "," << rs[2] << "," << rs[3];
  return o.str();
}

/// Parses rngText(); throws FormatError on anything else.
inline std::array<std::uint64_t, 4> parseRngText(const std::string& text) {
  std::array<std::uint64_t, 4> rs{};
  std::istringstream r(text);
  char comma;
  r >> rs[0] >> comma >> rs[1] >> comma >> rs[2] >> comma >> rs[3];
  if (!r) throw FormatError("bad rng state");
  return rs;
}

}  // namespace drqn::rl::detail
