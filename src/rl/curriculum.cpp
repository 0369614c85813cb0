/// @file Curriculum scheduler.
#include "drqn/rl/curriculum.hpp"

#include "drqn/rl/serialize.hpp"
#include "drqn/rl/tensor.hpp"

#include <sstream>

namespace drqn::rl {

CurriculumConfig paperCurriculum() {
  CurriculumConfig c;
  const double rings[5][3] = {{0.5, 1.0, 2}, {1.0, 2.0, 4}, {1.0, 3.0, 6}, {2.0, 3.0, 8}, {3.0, 4.0, 10}};
  for (int i = 0; i < 5; ++i)
    c.levels.push_back({"level" + std::to_string(i),
                        {{"goal_min_m", rings[i][0]}, {"goal_max_m", rings[i][1]}, {"obstacles", rings[i][2]}}});
  return c;
}

Curriculum::Curriculum(CurriculumConfig config) : config_(std::move(config)) {
  if (config_.levels.empty()) throw ConfigError("Curriculum: at least one level is required");
  if (config_.window < 1) throw ConfigError("Curriculum: window must be >= 1, got " + std::to_string(config_.window));
  if (!(config_.threshold > 0 && config_.threshold <= 1))
    throw ConfigError("Curriculum: threshold must be in (0, 1], got " + std::to_string(config_.threshold));
  if (config_.start_level < 0 || config_.start_level >= levels())
    throw ConfigError("Curriculum: start level " + std::to_string(config_.start_level) + " out of range");
  level_ = config_.start_level;
}

double Curriculum::param(const std::string& key) const {
  const auto it = current().params.find(key);
  if (it == current().params.end())
    throw ConfigError("Curriculum: level '" + current().name + "' has no parameter '" + key + "'");
  return it->second;
}

double Curriculum::successRate() const {
  if (recent_.empty()) return 0.0;
  int s = 0;
  for (bool b : recent_) s += b;
  return static_cast<double>(s) / static_cast<double>(recent_.size());
}

bool Curriculum::record(bool success) {
  ++episodes_;
  recent_.push_back(success);
  if (static_cast<int>(recent_.size()) > config_.window) recent_.pop_front();
  int successes = 0;
  for (bool b : recent_) successes += b;
  if (level_ + 1 < levels() && static_cast<int>(recent_.size()) == config_.window &&
      successes >= config_.threshold * config_.window) {
    history_.push_back({episodes_, level_, level_ + 1, successRate()});
    ++level_;
    recent_.clear();
    return true;
  }
  return false;
}

void Curriculum::restore(int level, std::deque<bool> window) {
  if (level < 0 || level >= levels()) throw FormatError("curriculum level " + std::to_string(level) + " out of range");
  while (static_cast<int>(window.size()) > config_.window) window.pop_front();
  level_ = level;
  recent_ = std::move(window);
}

std::string Curriculum::historyText() const {
  std::ostringstream o;
  for (const auto& e : history_)
    o << "episode=" << e.episode << " level " << e.from << " -> " << e.to << " ("
      << config_.levels[static_cast<std::size_t>(e.to)].name << ") success_rate=" << e.success_rate << "\n";
  return o.str();
}

std::string Curriculum::saveState() const {
  std::ostringstream o;
  o.precision(17);
  o << "level=" << level_ << "\nepisodes=" << episodes_ << "\nrecent=";
  for (bool b : recent_) o << (b ? '1' : '0');
  o << "\nhistory=";
  for (std::size_t i = 0; i < history_.size(); ++i)
    o << (i ? ";" : "") << history_[i].episode << "," << history_[i].from << "," << history_[i].to << ","
      << history_[i].success_rate;
  o << "\n";
  return o.str();
}

void Curriculum::loadState(const std::string& text) {
  try {
    const auto kv = parseKeyValues(text);
    const int lvl = std::stoi(requireKey(kv, "level"));
    if (lvl < 0 || lvl >= levels()) throw FormatError("curriculum level " + std::to_string(lvl) + " out of range");
    std::deque<bool> recent;
    for (char ch : requireKey(kv, "recent")) {
      if (ch != '0' && ch != '1') throw FormatError("curriculum: bad 'recent' value");
      recent.push_back(ch == '1');
    }
    std::vector<Event> hist;
    std::istringstream h(requireKey(kv, "history"));
    std::string item;
    while (std::getline(h, item, ';')) {
      Event e{};
      char c1, c2, c3;
      std::istringstream is(item);
      if (!(is >> e.episode >> c1 >> e.from >> c2 >> e.to >> c3 >> e.success_rate))
        throw FormatError("curriculum: bad history entry '" + item + "'");
      hist.push_back(e);
    }
    level_ = lvl;
    episodes_ = std::stoll(requireKey(kv, "episodes"));
    recent_ = recent;
    history_ = hist;
  } catch (const std::logic_error& e) {
    throw FormatError(std::string("curriculum state: ") + e.what());
  }
}

}  // namespace drqn::rl
