/// @file trainer_checkpoint.cpp  The Trainer's checkpoints: writing them and resuming exactly.
#include "drqn/nav/train/trainer.hpp"

#include "trainer_detail.hpp"
#include "drqn/nav/eval/plot.hpp"
#include "drqn/rl/serialize.hpp"
#include "drqn/sim/vector_env.hpp"
#include "drqn/core/yaml.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <deque>
#include <filesystem>
#include <fstream>
#include <limits>
#include <sstream>

namespace drqn::nav {
namespace fs = std::filesystem;
using namespace detail;  // the shared file helpers (trainer_detail.hpp)

void Trainer::writeCheckpoint() {
  const fs::path dir(out_dir_);
  appendLogs();
  if (!episodes_.empty()) writeCurve();
  if (agent_) {
    agent_->saveCheckpoint((dir / "checkpoint.bin.tmp").string(), /*include_replay=*/true);
  } else {
    ppo_->saveCheckpoint((dir / "checkpoint.bin.tmp").string());
  }
  const bool slot_state = ppo_ || config_.agent.stored_state;
  if (slot_state) writeSlotState((dir / "slots.bin").string());
  YAML::Node st;
  st["env_steps"] = env_steps_;
  st["update_debt"] = hexDouble(update_debt_);
  st["level"] = curriculum_->level();
  std::string w;
  for (bool v : curriculum_->window()) w += v ? '1' : '0';
  st["window"] = w;
  st["best_eval"] = hexDouble(best_eval_);
  st["next_eval"] = next_eval_;
  st["next_checkpoint"] = next_checkpoint_;
  st["loss_sum"] = hexDouble(loss_sum_);
  st["q_sum"] = hexDouble(q_sum_);
  st["loss_count"] = loss_count_;
  st["last_loss"] = hexDouble(last_loss_);
  st["wall_s"] = hexDouble(wall_offset_s_ + (nowSeconds() - start_wall_));
  for (const auto& s : slots_) {
    YAML::Node e;
    e["episode"] = s->episode;
    e["level"] = s->level;
    e["actions"] = s->actions;
    const auto rs = s->rng.state();
    for (auto v : rs) e["rng"].push_back(std::to_string(v));
    st["envs"].push_back(e);
  }
  // Under MPI: the next episode index of each actor slot ("rank.slot"), where a resumed run's
  // actors start.
  for (const auto& [key, next] : actor_episodes_) st["actors"][key] = next;
  core::writeFileAtomically<Error>((dir / "trainer_state.yaml").string(), YAML::Dump(st) + "\n");
  fs::rename(dir / "checkpoint.bin.tmp", dir / "checkpoint.bin");
}

namespace {

template <typename T>
rl::TensorRecord rawTensor(const std::string& name, rl::DType dtype, std::vector<std::uint64_t> shape,
                           const T* data, std::size_t count) {
  rl::TensorRecord t;
  t.name = name;
  t.dtype = dtype;
  t.shape = std::move(shape);
  t.data.resize(count * sizeof(T));
  if (count) std::memcpy(t.data.data(), data, count * sizeof(T));  // little-endian host (x86-64)
  return t;
}

template <typename T>
void readRaw(const rl::Container& c, const std::string& name, rl::DType dtype, std::size_t count, T* out) {
  const rl::TensorRecord* t = c.find(name);
  if (!t || t->dtype != dtype || t->data.size() != count * sizeof(T)) {
    throw Error("slots.bin: tensor " + name + " is missing or has another size");
  }
  if (count) std::memcpy(out, t->data.data(), count * sizeof(T));
}

}  // namespace

// slots.bin: per environment the LSTM state carried by stored-state acting and PPO's steps since
// the last update (inputs, states, actions, log-probabilities, values, rewards, flags).
void Trainer::writeSlotState(const std::string& path) const {
  const auto& net = config_.networkConfig();
  const std::size_t per_step = static_cast<std::size_t>(net.historyFrames()) * net.map_height * net.map_width;
  const std::size_t sd = static_cast<std::size_t>(net.state_dim);
  rl::Container c;
  c.kind = rl::FileKind::Checkpoint;
  c.architecture = net.toText();
  std::ostringstream meta;
  meta << "content=trainer_slots\nslots=" << slots_.size() << "\n";
  for (std::size_t i = 0; i < slots_.size(); ++i) {
    const EnvSlot& s = *slots_[i];
    const std::string k = "slot" + std::to_string(i) + ".";
    if (s.selector.carryState()) {
      const auto H = static_cast<std::uint64_t>(net.lstm_hidden);
      c.tensors.push_back(rawTensor(k + "h", rl::DType::Float32, {H}, s.selector.stateH().data(), H));
      c.tensors.push_back(rawTensor(k + "c", rl::DType::Float32, {H}, s.selector.stateC().data(), H));
    }
    const std::size_t n = s.seg_steps.size();
    meta << k << "steps=" << n << "\n";
    if (n == 0) continue;
    std::vector<std::int32_t> actions(n);
    std::vector<float> values(4 * n);
    std::vector<std::uint8_t> flags(2 * n);
    for (std::size_t t = 0; t < n; ++t) {
      const auto& st = s.seg_steps[t];
      actions[t] = st.action;
      values[4 * t] = st.logp, values[4 * t + 1] = st.value, values[4 * t + 2] = st.reward, values[4 * t + 3] = st.bootstrap;
      flags[2 * t] = st.terminal, flags[2 * t + 1] = st.episode_end;
    }
    const auto N = static_cast<std::uint64_t>(n);
    c.tensors.push_back(rawTensor(k + "maps", rl::DType::UInt8, {N, per_step}, s.seg_maps.data(), n * per_step));
    c.tensors.push_back(rawTensor(k + "states", rl::DType::Float32, {N, sd}, s.seg_states.data(), n * sd));
    c.tensors.push_back(rawTensor(k + "actions", rl::DType::Int32, {N}, actions.data(), n));
    c.tensors.push_back(rawTensor(k + "values", rl::DType::Float32, {N, 4}, values.data(), 4 * n));
    c.tensors.push_back(rawTensor(k + "flags", rl::DType::UInt8, {N, 2}, flags.data(), 2 * n));
  }
  c.metadata = meta.str();
  rl::writeContainer(path, c);
}

void Trainer::readSlotState(const std::string& path) {
  if (!fs::exists(path)) throw Error(path + ": missing (needed to resume a PPO or stored-state run)");
  const auto& net = config_.networkConfig();
  const std::size_t per_step = static_cast<std::size_t>(net.historyFrames()) * net.map_height * net.map_width;
  const std::size_t sd = static_cast<std::size_t>(net.state_dim);
  try {
    const rl::Container c = rl::readContainer(path, rl::FileKind::Checkpoint);
    const auto kv = rl::parseKeyValues(c.metadata);
    if (rl::requireKey(kv, "content") != "trainer_slots" || c.architecture != net.toText() ||
        std::stoul(rl::requireKey(kv, "slots")) != slots_.size()) {
      throw Error("written for another configuration");
    }
    for (std::size_t i = 0; i < slots_.size(); ++i) {
      EnvSlot& s = *slots_[i];
      const std::string k = "slot" + std::to_string(i) + ".";
      if (s.selector.carryState()) {
        rl::Matrix<float> h(net.lstm_hidden, 1), cc(net.lstm_hidden, 1);
        readRaw(c, k + "h", rl::DType::Float32, static_cast<std::size_t>(net.lstm_hidden), h.data());
        readRaw(c, k + "c", rl::DType::Float32, static_cast<std::size_t>(net.lstm_hidden), cc.data());
        s.selector.setCarriedState(h, cc);
      }
      const std::size_t n = std::stoul(rl::requireKey(kv, k + "steps"));
      s.seg_maps.assign(n * per_step, 0);
      s.seg_states.assign(n * sd, 0.0f);
      s.seg_steps.assign(n, rl::PpoAgent::Step{0, 0.0f, 0.0f, 0.0f, false, false, 0.0f});
      if (n == 0) continue;
      std::vector<std::int32_t> actions(n);
      std::vector<float> values(4 * n);
      std::vector<std::uint8_t> flags(2 * n);
      readRaw(c, k + "maps", rl::DType::UInt8, n * per_step, s.seg_maps.data());
      readRaw(c, k + "states", rl::DType::Float32, n * sd, s.seg_states.data());
      readRaw(c, k + "actions", rl::DType::Int32, n, actions.data());
      readRaw(c, k + "values", rl::DType::Float32, 4 * n, values.data());
      readRaw(c, k + "flags", rl::DType::UInt8, 2 * n, flags.data());
      for (std::size_t t = 0; t < n; ++t) {
        s.seg_steps[t] = {actions[t], values[4 * t], values[4 * t + 1], values[4 * t + 2],
                          flags[2 * t] != 0, flags[2 * t + 1] != 0, values[4 * t + 3]};
      }
    }
  } catch (const Error& e) {
    throw Error(path + ": " + e.what());
  } catch (const std::exception& e) {  // rl::FormatError, std::stoul
    throw Error(path + ": " + e.what());
  }
}

void Trainer::restoreCheckpoint() {
  const fs::path dir(out_dir_);
  if (!fs::exists(dir / "trainer_state.yaml")) throw Error(out_dir_ + ": trainer_state.yaml is missing");
  try {
    if (agent_) {
      agent_->loadCheckpoint((dir / "checkpoint.bin").string());
    } else {
      ppo_->loadCheckpoint((dir / "checkpoint.bin").string());
    }
  } catch (const std::exception& e) {
    throw Error(out_dir_ + "/checkpoint.bin: " + e.what() + " (was it written with this configuration?)");
  }
  YAML::Node st;
  try {
    st = core::loadYamlFile((dir / "trainer_state.yaml").string());
  } catch (const YAML::Exception& e) {
    throw Error((dir / "trainer_state.yaml").string() + ": " + e.what());
  }
  env_steps_ = st["env_steps"].as<std::int64_t>();
  update_debt_ = parseDouble(st["update_debt"].as<std::string>());
  std::deque<bool> window;
  for (char ch : st["window"].as<std::string>("")) window.push_back(ch == '1');
  curriculum_->restore(st["level"].as<int>(), std::move(window));
  best_eval_ = parseDouble(st["best_eval"].as<std::string>());
  next_eval_ = st["next_eval"].as<std::int64_t>();
  next_checkpoint_ = st["next_checkpoint"].as<std::int64_t>();
  loss_sum_ = parseDouble(st["loss_sum"].as<std::string>());
  q_sum_ = parseDouble(st["q_sum"].as<std::string>());
  loss_count_ = st["loss_count"].as<int>();
  last_loss_ = parseDouble(st["last_loss"].as<std::string>());
  wall_offset_s_ = parseDouble(st["wall_s"].as<std::string>());
  if (const YAML::Node actors = st["actors"]) {
    for (const auto& kv : actors) actor_episodes_[kv.first.as<std::string>()] = kv.second.as<std::uint64_t>();
  }
  const YAML::Node envs = st["envs"];
  if (!envs || envs.size() != slots_.size()) {
    throw Error(out_dir_ + "/trainer_state.yaml: holds " + std::to_string(envs ? envs.size() : 0) +
                " environments, the configuration " + std::to_string(slots_.size()));
  }
  // Each environment is rebuilt by replaying its running episode's actions from its seed.
  const auto& net = config_.networkConfig();
  const rl::Network<float>& model = network();
  for (std::size_t i = 0; i < slots_.size(); ++i) {
    EnvSlot& s = *slots_[i];
    s.episode = envs[i]["episode"].as<std::uint64_t>();
    startEpisode(s, envs[i]["level"].as<int>());
    for (int a : envs[i]["actions"].as<std::vector<int>>()) {
      teacherLabel(s);  // the teacher sees the episode again, so its state is as it was
      sim::StepResult r = s.env.step(a);
      if (s.steering) s.steering->steer(r.observation);
      s.actions.push_back(a);
      s.rewards.push_back(static_cast<float>(r.reward));
      s.ret += r.reward;
      s.pushFrame(r.observation, net.map_height, net.map_width);
      s.obs = std::move(r.observation);
      s.selector.push(newestFrame(s.obs, net.map_height, net.map_width), model);
    }
    std::array<std::uint64_t, 4> rs{};
    for (int k = 0; k < 4; ++k) rs[k] = std::stoull(envs[i]["rng"][k].as<std::string>());
    s.rng.setState(rs);
  }
  // PPO's partial rollouts and the carried LSTM states of stored-state acting.
  if (ppo_ || config_.agent.stored_state) readSlotState((dir / "slots.bin").string());
  // Logs written at the checkpoint.
  for (const auto& r : readCsv(dir / "log.csv")) {
    if (r.size() < 12) continue;
    EpisodeLog e;
    e.env_steps = std::stoll(r[0]), e.episode = std::stoll(r[1]), e.level = std::stoi(r[2]);
    e.episode_return = parseDouble(r[3]);
    e.success = r[4] == "1", e.collision = r[5] == "1", e.timeout = r[6] == "1";
    e.length = std::stoi(r[7]), e.epsilon = parseDouble(r[8]);
    e.mean_loss = parseDouble(r[9]), e.mean_q = parseDouble(r[10]);
    if (r.size() >= 13) {  // with the rank column (logs before it have 12)
      e.rank = std::stoi(r[11]), e.wall_s = parseDouble(r[12]);
    } else {
      e.wall_s = parseDouble(r[11]);
    }
    episodes_.push_back(e);
  }
  for (const auto& r : readCsv(dir / "eval.csv")) {
    if (r.size() < 11) continue;
    EvalLog e;
    e.env_steps = std::stoll(r[0]), e.updates = std::stoll(r[1]), e.level = std::stoi(r[2]);
    e.metrics.scenario = "heldout";
    e.metrics.episodes = std::stoi(r[3]);
    e.metrics.success_rate = parseDouble(r[4]), e.metrics.collision_rate = parseDouble(r[5]);
    e.metrics.timeout_rate = parseDouble(r[6]), e.metrics.expected_return = parseDouble(r[7]);
    e.metrics.reach_time = parseDouble(r[8]), e.metrics.aavc = parseDouble(r[9]);
    e.wall_s = parseDouble(r[10]);
    evals_.push_back(e);
  }
}

}  // namespace drqn::nav
