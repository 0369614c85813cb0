/// @file Sequence replay.
#include "drqn/rl/replay.hpp"

#include <algorithm>
#include <cstring>
#include <sstream>

namespace drqn::rl {

SequenceReplay::SequenceReplay(const ReplayConfig& config) : config_(config), rng_(config.seed) {
  if (config.capacity < 2) throw ConfigError("ReplayConfig: capacity must be >= 2");
  if (config.history < 1) throw ConfigError("ReplayConfig: history must be >= 1");
  if (config.burn_in < 0 || config.lstm_hidden < 0 || config.teacher_margins < 0)
    throw ConfigError("ReplayConfig: negative burn_in, lstm_hidden or teacher_margins");
  if (config.map_height < 1 || config.map_width < 1 || config.state_dim < 0) throw ConfigError("ReplayConfig: bad sizes");
  hw_ = static_cast<std::size_t>(config.map_height) * config.map_width;
  const std::size_t n = config.capacity;
  maps_.assign(n * hw_, 0);
  states_.assign(n * static_cast<std::size_t>(config.state_dim), 0.0f);
  rnn_.assign(n * 2 * static_cast<std::size_t>(config.lstm_hidden), 0.0f);
  actions_.assign(n, 0);
  teachers_.assign(n, -1);
  margins_.assign(n * static_cast<std::size_t>(config.teacher_margins), 255);
  rewards_.assign(n, 0.0f);
  flags_.assign(n, 0);
  starts_.assign(n, 0);
}

std::size_t SequenceReplay::memoryBytes() const {
  return maps_.size() + sizeof(float) * (states_.size() + rnn_.size() + rewards_.size()) +
         sizeof(std::int32_t) * actions_.size() + teachers_.size() + margins_.size() + flags_.size() + sizeof(std::uint64_t) * starts_.size();
}

void SequenceReplay::push(const Frame& f, const float* h, const float* c, std::uint64_t episode_start) {
  const std::size_t s = slot(next_);
  std::memcpy(maps_.data() + s * hw_, f.map, hw_);
  if (config_.state_dim > 0)
    std::memcpy(states_.data() + s * config_.state_dim, f.state, sizeof(float) * config_.state_dim);
  if (config_.lstm_hidden > 0) {
    const std::size_t H = static_cast<std::size_t>(config_.lstm_hidden);
    float* dst = rnn_.data() + s * 2 * H;
    if (h) std::memcpy(dst, h, sizeof(float) * H); else std::fill(dst, dst + H, 0.0f);
    if (c) std::memcpy(dst + H, c, sizeof(float) * H); else std::fill(dst + H, dst + 2 * H, 0.0f);
  }
  flags_[s] = 0;
  actions_[s] = 0;
  teachers_[s] = -1;
  if (config_.teacher_margins > 0) {
    const auto M = static_cast<std::size_t>(config_.teacher_margins);
    std::fill(margins_.begin() + static_cast<std::ptrdiff_t>(s * M), margins_.begin() + static_cast<std::ptrdiff_t>((s + 1) * M),
              std::uint8_t{255});
  }
  rewards_[s] = 0;
  starts_[s] = episode_start;
  ++next_;
  size_ = std::min(size_ + 1, config_.capacity);
}

void SequenceReplay::beginEpisode(const Frame& first, const float* h, const float* c) {
  checkFrame(first, config_.map_height, config_.map_width, config_.state_dim);
  current_start_ = next_;
  push(first, h, c, current_start_);
  open_ = true;
}

void SequenceReplay::append(int action, float reward, bool terminal, const Frame& next, const float* h,
                            const float* c, int teacher, const std::uint8_t* margins) {
  if (!open_) throw Error("SequenceReplay::append: no running episode (call beginEpisode first)");
  if (teacher < -1 || teacher > 127)
    throw Error("SequenceReplay::append: teacher action " + std::to_string(teacher) + " outside [-1, 127]");
  checkFrame(next, config_.map_height, config_.map_width, config_.state_dim);
  const std::size_t s = slot(next_ - 1);
  push(next, h, c, current_start_);
  actions_[s] = action;
  teachers_[s] = static_cast<std::int8_t>(teacher);
  if (config_.teacher_margins > 0 && margins)
    std::memcpy(margins_.data() + s * static_cast<std::size_t>(config_.teacher_margins), margins,
                static_cast<std::size_t>(config_.teacher_margins));
  rewards_[s] = reward;
  flags_[s] = static_cast<std::uint8_t>(1 | (terminal ? 2 : 0));
  if (terminal) open_ = false;
}

std::uint64_t SequenceReplay::episodeStart(std::uint64_t g) const { return starts_[slot(g)]; }

std::uint64_t SequenceReplay::windowFrame(std::uint64_t g, int frames, int j) const {
  const std::uint64_t back = static_cast<std::uint64_t>(frames - 1 - j);
  const std::uint64_t start = episodeStart(g);
  return g >= start + back ? g - back : start;
}

bool SequenceReplay::valid(std::uint64_t g) const {
  if (g + 1 >= next_ || next_ - g > size_) return false;  // frame g and g+1 must be stored
  if (!(flags_[slot(g)] & 1)) return false;
  const std::uint64_t oldest = next_ - size_;
  const std::uint64_t first = windowFrame(g, config_.history + config_.burn_in, 0);
  return first >= oldest;
}

void SequenceReplay::sample(std::size_t batch, std::vector<TransitionRef>& out, int n_step, double gamma) {
  if (n_step < 1) throw Error("SequenceReplay::sample: n_step must be >= 1, got " + std::to_string(n_step));
  out.clear();
  if (size_ < 2) throw Error("SequenceReplay::sample: the replay holds no transition");
  const std::uint64_t oldest = next_ - size_;
  const std::size_t recent = std::min<std::size_t>(config_.recent, size_);
  std::size_t tries = 0;
  while (out.size() < batch) {
    const bool newest = config_.recent_share > 0 && recent > 0 && rng_.uniform() < config_.recent_share;
    const std::uint64_t g = newest ? next_ - recent + rng_.uniformInt(recent) : oldest + rng_.uniformInt(size_);
    if (valid(g)) {
      const std::size_t s = slot(g);
      TransitionRef t{g, actions_[s], rewards_[s], (flags_[s] & 2) != 0, 1, teachers_[s]};
      double sum = rewards_[s], discount = 1.0;
      // extend while the next transition of the same episode is recorded (frame g + k + 1 stored)
      while (t.steps < n_step && !t.terminal && g + t.steps + 1 < next_ && (flags_[slot(g + t.steps)] & 1)) {
        const std::size_t sk = slot(g + t.steps);
        discount *= gamma;
        sum += discount * rewards_[sk];
        t.terminal = (flags_[sk] & 2) != 0;
        ++t.steps;
      }
      t.reward = static_cast<float>(sum);
      out.push_back(t);
      tries = 0;
    } else if (++tries > 100000) {
      throw Error("SequenceReplay::sample: no valid transition among " + std::to_string(size_) + " frames");
    }
  }
}

const std::uint8_t* SequenceReplay::map(std::uint64_t g) const { return maps_.data() + slot(g) * hw_; }
const float* SequenceReplay::state(std::uint64_t g) const {
  return states_.data() + slot(g) * static_cast<std::size_t>(config_.state_dim);
}
const float* SequenceReplay::storedH(std::uint64_t g) const {
  if (config_.lstm_hidden == 0) return nullptr;
  return rnn_.data() + slot(g) * 2 * static_cast<std::size_t>(config_.lstm_hidden);
}
const float* SequenceReplay::storedC(std::uint64_t g) const {
  if (config_.lstm_hidden == 0) return nullptr;
  return storedH(g) + config_.lstm_hidden;
}

namespace {
template <typename T>
TensorRecord raw(const std::string& name, DType dt, const std::vector<T>& v) {
  TensorRecord t;
  t.name = name;
  t.dtype = dt;
  t.shape = {static_cast<std::uint64_t>(v.size())};
  t.data.resize(v.size() * sizeof(T));
  if (!v.empty()) std::memcpy(t.data.data(), v.data(), t.data.size());
  return t;
}
// A record of `v`'s bytes without a copy: valid while `v` is unchanged (a checkpoint written at once).
template <typename T>
TensorRecord rawView(const std::string& name, DType dt, const std::vector<T>& v) {
  TensorRecord t;
  t.name = name;
  t.dtype = dt;
  t.shape = {static_cast<std::uint64_t>(v.size() * sizeof(T) / dtypeSize(dt))};
  t.view = reinterpret_cast<const std::uint8_t*>(v.data());
  return t;
}
template <typename T>
void unraw(const Container& c, const std::string& name, DType dt, std::vector<T>& v) {
  const TensorRecord* t = c.find(name);
  if (!t) throw FormatError("checkpoint: tensor '" + name + "' missing");
  if (t->dtype != dt || t->data.size() != v.size() * sizeof(T))
    throw FormatError("checkpoint: tensor '" + name + "' does not match the replay configuration");
  if (!v.empty()) std::memcpy(v.data(), t->data.data(), t->data.size());
}
}  // namespace

void SequenceReplay::save(std::vector<TensorRecord>& out) const {
  // The buffers are stored whole (slot order); little-endian hosts only (as writeContainer).
  out.push_back(rawView("replay.maps", DType::UInt8, maps_));
  out.push_back(rawView("replay.states", DType::Float32, states_));
  out.push_back(rawView("replay.rnn", DType::Float32, rnn_));
  out.push_back(rawView("replay.actions", DType::Int32, actions_));
  // int8 labels as their two's-complement bytes (−1 = 0xFF): the container has no int8 type
  out.push_back(rawView("replay.teachers", DType::UInt8, teachers_));
  if (config_.teacher_margins > 0) out.push_back(rawView("replay.margins", DType::UInt8, margins_));
  out.push_back(rawView("replay.rewards", DType::Float32, rewards_));
  out.push_back(rawView("replay.flags", DType::UInt8, flags_));
  out.push_back(rawView("replay.starts", DType::UInt64, starts_));
  const auto rs = rng_.state();
  std::vector<std::uint64_t> counters{config_.capacity, next_, size_, open_ ? 1u : 0u, current_start_,
                                      rs[0], rs[1], rs[2], rs[3]};
  out.push_back(raw("replay.counters", DType::UInt64, counters));
}

void SequenceReplay::load(const Container& c) {
  std::vector<std::uint64_t> counters(9);
  unraw(c, "replay.counters", DType::UInt64, counters);
  if (counters[0] != config_.capacity)
    throw FormatError("checkpoint: replay capacity " + std::to_string(counters[0]) + " differs from the configured " +
                      std::to_string(config_.capacity));
  unraw(c, "replay.maps", DType::UInt8, maps_);
  unraw(c, "replay.states", DType::Float32, states_);
  unraw(c, "replay.rnn", DType::Float32, rnn_);
  unraw(c, "replay.actions", DType::Int32, actions_);
  if (c.find("replay.teachers")) {
    std::vector<std::uint8_t> teacher_bytes(teachers_.size());
    unraw(c, "replay.teachers", DType::UInt8, teacher_bytes);
    for (std::size_t i = 0; i < teacher_bytes.size(); ++i) {
      const auto v = static_cast<std::int8_t>(teacher_bytes[i]);
      if (v < -1) throw FormatError("checkpoint: tensor 'replay.teachers' holds the label " + std::to_string(v));
      teachers_[i] = v;
    }
  } else {
    std::fill(teachers_.begin(), teachers_.end(), std::int8_t{-1});  // written before teacher labels
  }
  if (c.find("replay.margins") && config_.teacher_margins == 0)
    throw FormatError("checkpoint: the replay holds teacher margins, the configuration none");
  if (c.find("replay.margins"))
    unraw(c, "replay.margins", DType::UInt8, margins_);
  else
    std::fill(margins_.begin(), margins_.end(), std::uint8_t{255});  // written without margins
  unraw(c, "replay.rewards", DType::Float32, rewards_);
  unraw(c, "replay.flags", DType::UInt8, flags_);
  unraw(c, "replay.starts", DType::UInt64, starts_);
  next_ = counters[1];
  size_ = static_cast<std::size_t>(counters[2]);
  open_ = counters[3] != 0;
  current_start_ = counters[4];
  rng_.setState({counters[5], counters[6], counters[7], counters[8]});
}

}  // namespace drqn::rl
