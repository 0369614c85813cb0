/// @file Curriculum scheduler: levels with parameters, level-up on the success rate over the last
/// W episodes, history of level changes. Hands out parameters; knows nothing of the simulator.
#pragma once

#include <cstdint>
#include <deque>
#include <map>
#include <string>
#include <vector>

namespace drqn::rl {

/// One difficulty level: a name and named numeric parameters the environment interprets
/// (e.g. goal_min_m, goal_max_m, obstacles).
struct CurriculumLevel {
  std::string name;
  std::map<std::string, double> params;
};

struct CurriculumConfig {
  std::vector<CurriculumLevel> levels;  ///< easiest first; at least one
  int window = 100;                     ///< W: episodes over which the success rate is measured
  double threshold = 0.8;               ///< level up when the rate over the last W episodes ≥ this
  int start_level = 0;                  ///< the level of the first episode
};

/// The authors' staged goal rings (0.5–1, 1–2, 1–3, 2–3 m) with rising obstacle counts, and a
/// final level of 3–4 m (DESIGN.md: evaluation distances of 3 m or more). Parameters:
/// goal_min_m, goal_max_m, obstacles.
CurriculumConfig paperCurriculum();

class Curriculum {
 public:
  /// Throws ConfigError for no levels, W < 1, a threshold outside (0, 1] or a start level out of range.
  explicit Curriculum(CurriculumConfig config);
  int level() const { return level_; }
  int levels() const { return static_cast<int>(config_.levels.size()); }
  const CurriculumLevel& current() const { return config_.levels[static_cast<std::size_t>(level_)]; }
  /// Parameter `key` of the current level; throws ConfigError naming a missing key.
  double param(const std::string& key) const;
  /// Records one finished episode; returns true when it raised the level: W episodes recorded
  /// at this level and successes ≥ threshold · W (the window then restarts empty). The last
  /// level is never left.
  bool record(bool success);
  /// Success rate over the episodes recorded at this level (at most the last W).
  double successRate() const;
  std::int64_t episodes() const { return episodes_; }
  /// The outcomes recorded at this level, oldest first (at most the last W).
  const std::deque<bool>& window() const { return recent_; }
  /// Sets the level and its window (e.g. from a checkpoint; the last W outcomes are kept);
  /// the episode count and history stay. Throws FormatError for a level out of range.
  void restore(int level, std::deque<bool> window);

  struct Event {
    std::int64_t episode;  ///< episodes recorded when the level changed
    int from, to;
    double success_rate;
  };
  const std::vector<Event>& history() const { return history_; }
  /// History as lines "episode=<n> level <from> -> <to> (<name>) success_rate=<r>".
  std::string historyText() const;
  /// Level, counters, window and history as key=value text (for checkpoints).
  std::string saveState() const;
  /// Restores saveState(); throws FormatError on malformed text or a level out of range.
  void loadState(const std::string& text);

 private:
  CurriculumConfig config_;
  int level_ = 0;
  std::int64_t episodes_ = 0;
  std::deque<bool> recent_;
  std::vector<Event> history_;
};

}  // namespace drqn::rl
