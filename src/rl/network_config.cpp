/// @file network_config.cpp  NetworkConfig: validation, the architecture text of model files,
/// and the paper's DRQN, the 3-frame DQN and the PPO architectures.
#include "drqn/rl/network.hpp"

#include <cmath>
#include <map>
#include <sstream>

namespace drqn::rl {

namespace {
[[noreturn]] void bad(const std::string& what) { throw ConfigError("NetworkConfig: " + what); }
const char* activationName(Activation a) {
  switch (a) {
    case Activation::Identity: return "identity";
    case Activation::Relu: return "relu";
    case Activation::LeakyRelu: return "leaky_relu";
  }
  return "?";
}
}  // namespace

void NetworkConfig::validate() const {
  if (map_height < 1 || map_width < 1) bad("map size must be positive");
  if (frames_per_step < 1) bad("frames_per_step must be >= 1, got " + std::to_string(frames_per_step));
  if (unroll < 1) bad("unroll must be >= 1, got " + std::to_string(unroll));
  if (lstm_hidden < 0) bad("lstm_hidden must be >= 0");
  if (lstm_hidden == 0 && unroll != 1) bad("unroll must be 1 without an LSTM, got " + std::to_string(unroll));
  if (state_dim < 0) bad("state_dim must be >= 0");
  if (convs.empty()) bad("at least one convolution is required");
  if (num_actions < 1) bad("num_actions must be >= 1");
  for (int w : fc)
    if (w < 1) bad("fc widths must be positive");
  if (!(leaky_slope >= 0.0 && leaky_slope < 1.0)) bad("leaky_slope must be in [0, 1)");
  int h = map_height, w = map_width;
  for (std::size_t i = 0; i < convs.size(); ++i) {
    const ConvSpec& c = convs[i];
    if (c.channels < 1 || c.kernel < 1 || c.stride < 1) bad("conv" + std::to_string(i) + " has a non-positive size");
    if (c.kernel > h || c.kernel > w)
      bad("conv" + std::to_string(i) + " kernel " + std::to_string(c.kernel) + " exceeds its " +
          std::to_string(h) + "x" + std::to_string(w) + " input");
    h = (h - c.kernel) / c.stride + 1;
    w = (w - c.kernel) / c.stride + 1;
  }
  // Sizes a network of this kind could have: a corrupt or mistyped file is named here, not by
  // std::bad_alloc.
  auto atMost = [](const std::string& what, long long v, long long limit) {
    if (v > limit) bad(what + " = " + std::to_string(v) + " is larger than " + std::to_string(limit));
  };
  atMost("map_height", map_height, 4096);
  atMost("map_width", map_width, 4096);
  atMost("frames_per_step", frames_per_step, 64);
  atMost("unroll", unroll, 1024);
  atMost("state_dim", state_dim, 65536);
  atMost("lstm_hidden", lstm_hidden, 65536);
  atMost("num_actions", num_actions, 65536);
  for (std::size_t i = 0; i < fc.size(); ++i) atMost("fc[" + std::to_string(i) + "]", fc[i], 65536);
  for (std::size_t i = 0; i < convs.size(); ++i) atMost("conv" + std::to_string(i) + " channels", convs[i].channels, 4096);
  long long params = 0, in = frames_per_step;
  for (const ConvSpec& c : convs) {
    params += in * c.channels * c.kernel * c.kernel;
    in = c.channels;
  }
  in = in * h * w + state_dim;
  if (lstm_hidden > 0) {
    params += 4LL * lstm_hidden * (in + lstm_hidden);
    in = lstm_hidden;
  }
  for (int width : fc) {
    params += in * width;
    in = width;
  }
  params += in * (num_actions + 1);
  atMost("the parameter count", params, 1LL << 30);
}

std::string NetworkConfig::toText() const {
  std::ostringstream o;
  o.precision(17);
  o << "kind=" << (kind == NetworkKind::QNetwork ? "q" : "actor_critic") << "\n";
  o << "map_height=" << map_height << "\nmap_width=" << map_width << "\n";
  o << "frames_per_step=" << frames_per_step << "\nunroll=" << unroll << "\nstate_dim=" << state_dim << "\n";
  o << "convs=";
  for (std::size_t i = 0; i < convs.size(); ++i)
    o << (i ? "," : "") << convs[i].channels << ":" << convs[i].kernel << ":" << convs[i].stride;
  o << "\nlstm_hidden=" << lstm_hidden << "\nfc=";
  for (std::size_t i = 0; i < fc.size(); ++i) o << (i ? "," : "") << fc[i];
  o << "\nnum_actions=" << num_actions << "\ndueling=" << (dueling ? 1 : 0) << "\n";
  o << "activation=" << activationName(activation) << "\nleaky_slope=" << leaky_slope << "\n";
  o << "forget_bias=" << forget_bias << "\n";
  return o.str();
}

NetworkConfig NetworkConfig::fromText(const std::string& text) {
  NetworkConfig c;
  std::istringstream in(text);
  std::string line;
  // The whole of `v` read by `parse` (std::stoi or std::stod), else FormatError naming key `k`.
  auto toNumber = [](auto parse, const char* kind, const std::string& k, const std::string& v) {
    try {
      std::size_t pos = 0;
      const auto x = parse(v, &pos);
      if (pos != v.size()) throw std::invalid_argument(v);
      return x;
    } catch (const std::exception&) {
      throw FormatError(std::string("architecture: bad ") + kind + " for '" + k + "': '" + v + "'");
    }
  };
  auto toInt = [&](const std::string& k, const std::string& v) {
    return toNumber([](const std::string& s, std::size_t* p) { return std::stoi(s, p); }, "integer", k, v);
  };
  auto toDouble = [&](const std::string& k, const std::string& v) {
    return toNumber([](const std::string& s, std::size_t* p) { return std::stod(s, p); }, "number", k, v);
  };
  auto split = [](const std::string& v, char sep) {
    std::vector<std::string> parts;
    std::string cur;
    std::istringstream s(v);
    while (std::getline(s, cur, sep)) parts.push_back(cur);
    return parts;
  };
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#') continue;
    const auto eq = line.find('=');
    if (eq == std::string::npos) throw FormatError("architecture: line without '=': '" + line + "'");
    const std::string k = line.substr(0, eq), v = line.substr(eq + 1);
    if (k == "kind") {
      if (v == "q") c.kind = NetworkKind::QNetwork;
      else if (v == "actor_critic") c.kind = NetworkKind::ActorCritic;
      else throw FormatError("architecture: unknown kind '" + v + "'");
    } else if (k == "map_height") c.map_height = toInt(k, v);
    else if (k == "map_width") c.map_width = toInt(k, v);
    else if (k == "frames_per_step") c.frames_per_step = toInt(k, v);
    else if (k == "unroll") c.unroll = toInt(k, v);
    else if (k == "state_dim") c.state_dim = toInt(k, v);
    else if (k == "convs") {
      c.convs.clear();
      for (const auto& p : split(v, ',')) {
        const auto f = split(p, ':');
        if (f.size() != 3) throw FormatError("architecture: bad conv spec '" + p + "' (want filters:kernel:stride)");
        c.convs.push_back({toInt(k, f[0]), toInt(k, f[1]), toInt(k, f[2])});
      }
    } else if (k == "lstm_hidden") c.lstm_hidden = toInt(k, v);
    else if (k == "fc") {
      c.fc.clear();
      if (!v.empty())
        for (const auto& p : split(v, ',')) c.fc.push_back(toInt(k, p));
    } else if (k == "num_actions") c.num_actions = toInt(k, v);
    else if (k == "dueling") c.dueling = toInt(k, v) != 0;
    else if (k == "activation") {
      if (v == "identity") c.activation = Activation::Identity;
      else if (v == "relu") c.activation = Activation::Relu;
      else if (v == "leaky_relu") c.activation = Activation::LeakyRelu;
      else throw FormatError("architecture: unknown activation '" + v + "'");
    } else if (k == "leaky_slope") c.leaky_slope = toDouble(k, v);
    else if (k == "forget_bias") c.forget_bias = toDouble(k, v);
    else throw FormatError("architecture: unknown key '" + k + "'");
  }
  try {
    c.validate();
  } catch (const ConfigError& e) {
    throw FormatError(std::string("architecture: ") + e.what());
  }
  return c;
}

NetworkConfig drqnConfig() { return NetworkConfig{}; }

NetworkConfig dqnConfig(int frames) {
  NetworkConfig c;
  c.frames_per_step = frames;
  c.unroll = 1;
  c.lstm_hidden = 0;
  return c;
}

NetworkConfig ppoConfig(int frames) {
  NetworkConfig c = dqnConfig(frames);
  c.kind = NetworkKind::ActorCritic;
  c.dueling = false;
  return c;
}


}  // namespace drqn::rl
