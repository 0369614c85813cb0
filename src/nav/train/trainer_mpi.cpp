/// @file trainer_mpi.cpp  The Trainer under MPI: rank 0 learns, the other ranks act
/// (docs/scale-out.md: the messages, who sends what when).
#include "drqn/nav/train/trainer.hpp"

#include "trainer_detail.hpp"

#include "drqn/nav/distributed/comm.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <thread>

namespace drqn::nav {
using namespace detail;
using distributed::Comm;
using distributed::Reader;
using distributed::Writer;

namespace {

std::string actorKey(int rank, int slot) { return std::to_string(rank) + "." + std::to_string(slot); }

// kEpisode: slot, episode index, level, flags, return, then the frames and steps.
std::vector<std::uint8_t> packEpisode(const FinishedEpisode& d) {
  Writer w;
  w.put<std::int32_t>(d.slot);
  w.put<std::uint64_t>(d.episode);
  w.put<std::int32_t>(d.level);
  const std::uint8_t flags =
      static_cast<std::uint8_t>(d.mixed | d.success << 1 | d.collision << 2 | d.timeout << 3);
  w.put(flags);
  w.put(d.ret);
  w.putArray(d.maps.data(), d.maps.size());
  w.putArray(d.states.data(), d.states.size());
  std::vector<std::int32_t> actions(d.actions.begin(), d.actions.end());
  std::vector<std::int32_t> teachers(d.teachers.begin(), d.teachers.end());
  w.putArray(actions.data(), actions.size());
  w.putArray(teachers.data(), teachers.size());
  w.putArray(d.margins.data(), d.margins.size());
  w.putArray(d.rewards.data(), d.rewards.size());
  return std::move(w.bytes);
}

FinishedEpisode unpackEpisode(const std::vector<std::uint8_t>& bytes, int rank, std::size_t hw) {
  Reader r(bytes);
  FinishedEpisode d;
  d.rank = rank;
  d.slot = r.get<std::int32_t>();
  d.episode = r.get<std::uint64_t>();
  d.level = r.get<std::int32_t>();
  const auto flags = r.get<std::uint8_t>();
  d.mixed = flags & 1, d.success = flags & 2, d.collision = flags & 4, d.timeout = flags & 8;
  d.ret = r.get<double>();
  d.maps = r.getArray<std::uint8_t>();
  d.states = r.getArray<float>();
  const auto actions = r.getArray<std::int32_t>();
  const auto teachers = r.getArray<std::int32_t>();
  d.actions.assign(actions.begin(), actions.end());
  d.teachers.assign(teachers.begin(), teachers.end());
  d.margins = r.getArray<std::uint8_t>();
  d.rewards = r.getArray<float>();
  const std::size_t n = d.actions.size();
  if (!r.atEnd() || n == 0 || d.rewards.size() != n || d.maps.size() != (n + 1) * hw || d.states.size() != 4 * (n + 1) ||
      (d.labelled() && d.teachers.size() != n) ||
      (!d.margins.empty() && d.margins.size() != n * perception::kNumActions)) {
    throw Error("an episode from actor rank " + std::to_string(rank) + ": damaged (" + std::to_string(n) + " steps, " +
                std::to_string(d.maps.size()) + " map bytes)");
  }
  return d;
}

}  // namespace

// kStart / kWeights: env_steps, updates, level, (kStart: each slot's first episode index),
// then every parameter of the online network in order.
std::vector<std::uint8_t> Trainer::weightsMessage(int actor) const {
  Writer w;
  w.put<std::int64_t>(env_steps_);
  w.put<std::int64_t>(updates());
  w.put<std::int32_t>(curriculum_->level());
  std::vector<std::uint64_t> starts;
  if (actor > 0) {
    for (int i = 0; i < config_.train.num_envs; ++i) {
      const auto it = actor_episodes_.find(actorKey(actor, i));
      starts.push_back(it == actor_episodes_.end() ? 0 : it->second);
    }
  }
  w.putArray(starts.data(), starts.size());
  for (const auto* p : network().parameters()) w.putArray(p->value.data(), static_cast<std::size_t>(p->value.size()));
  return std::move(w.bytes);
}

void Trainer::applyWeights(const std::vector<std::uint8_t>& bytes, bool start) {
  Reader r(bytes);
  env_steps_ = r.get<std::int64_t>();
  r.get<std::int64_t>();  // updates: for the record
  const int level = r.get<std::int32_t>();
  const auto starts = r.getArray<std::uint64_t>();
  for (auto* p : acting_->parameters()) {
    const auto v = r.getArray<float>();
    if (v.size() != static_cast<std::size_t>(p->value.size())) throw Error("weights message: " + p->name + " has another size");
    std::copy(v.begin(), v.end(), p->value.data());
  }
  if (level != curriculum_->level()) curriculum_->restore(level, {});
  if (!start) return;
  if (starts.size() != slots_.size()) throw Error("start message: episode indices for another train.num_envs");
  for (std::size_t i = 0; i < slots_.size(); ++i) {
    slots_[i]->episode = starts[i];
    startEpisode(*slots_[i], level);
  }
}

void Trainer::runActor(const std::atomic<bool>&) {
  // The actor runs until the learner's stop message; a signal ends it at once (drqn-train
  // sets no handler on actors: the learner holds everything worth a checkpoint).
  Comm& c = *comm_;
  std::vector<std::uint8_t> msg;
  c.receive(distributed::kStart, msg, nullptr, 0);
  applyWeights(msg, true);
  const int threads = config_.train.threads;
  const std::size_t n = slots_.size();
  double last_sent = nowSeconds();
  for (;;) {
    if (c.poll(distributed::kStop, msg, nullptr, 0)) break;
    bool fresh = false;
    while (c.poll(distributed::kWeights, msg, nullptr, 0)) fresh = true;  // the newest counts
    if (fresh) applyWeights(msg, false);
    const std::size_t workers = std::min<std::size_t>(static_cast<std::size_t>(threads), n);
    rl::setThreads(threads);
    rl::parallelWorkers(static_cast<int>(workers), [&](int w) { stepSlots(static_cast<std::size_t>(w), n, workers); });
    env_steps_ += static_cast<std::int64_t>(n);  // the learner's count at the last weights, plus this actor's steps
    for (auto& s : slots_) {
      if (!s->finished) continue;
      c.send(0, distributed::kEpisode, packEpisode(s->done));
      s->finished = false;
      last_sent = nowSeconds();
    }
    if (nowSeconds() - last_sent >= 1.0) {
      c.send(0, distributed::kHeartbeat, {});
      last_sent = nowSeconds();
    }
  }
  while (c.poll(distributed::kWeights, msg, nullptr, 0)) {
  }  // weights sent before the stop, so that the learner's sends complete
  c.send(0, distributed::kDone, {});
}

void Trainer::runLearner(const std::atomic<bool>& stop, const std::function<void(const Progress&)>& report,
                         double report_every_s) {
  Comm& c = *comm_;
  start_wall_ = nowSeconds();
  const std::int64_t steps_at_start = env_steps_;
  const auto& net = config_.networkConfig();
  const std::size_t hw = static_cast<std::size_t>(net.map_height) * net.map_width;
  const double timeout = config_.train.actor_timeout_s;
  std::vector<double> last_seen(static_cast<std::size_t>(c.size()), nowSeconds());
  for (int r = 1; r < c.size(); ++r) c.send(r, distributed::kStart, weightsMessage(r));
  std::vector<std::uint8_t> msg;

  auto lost = [&](const std::string& what) {
    writeCheckpoint();
    throw Error(what + "; a checkpoint was written to " + out_dir_ + " (--resume continues, with any number of ranks)");
  };
  auto silentRank = [&]() {
    const double now = nowSeconds();
    for (int r = 1; r < c.size(); ++r)
      if (now - last_seen[static_cast<std::size_t>(r)] > timeout) return r;
    return 0;
  };
  auto heartbeats = [&]() {
    int from = 0;
    while (c.poll(distributed::kHeartbeat, msg, &from)) last_seen[static_cast<std::size_t>(from)] = nowSeconds();
  };
  auto ingest = [&](const std::vector<std::uint8_t>& bytes, int from) {
    FinishedEpisode d = unpackEpisode(bytes, from, hw);
    const auto steps = static_cast<std::int64_t>(d.actions.size());
    env_steps_ += steps;
    if (env_steps_ >= config_.train.learning_starts && agent_->canUpdate()) {
      // A learner slower than its actors does not run up a debt it could never pay (nor leave
      // one that a resumed run would pay in one go).
      update_debt_ = std::min(update_debt_ + static_cast<double>(steps) * config_.train.updates_per_step,
                              static_cast<double>(config_.train.sync_every));
    }
    std::uint64_t& next = actor_episodes_[actorKey(from, d.slot)];
    next = std::max(next, d.episode + 1);
    finishEpisode(d);
  };

  // A message under way is given up on a signal (its sender may be the rank that died, and
  // the checkpoint comes first) or after train.actor_timeout_s.
  c.setAbandon([&](double waited) { return stop.load() || waited > timeout; });
  struct Reset {
    Comm& c;
    ~Reset() { c.setAbandon(nullptr); }
  } reset{c};
  auto abandoned = [&](const distributed::Abandoned& e) {
    if (stop.load()) return;
    char what[160];
    std::snprintf(what, sizeof what,
                  "a message from actor rank %d stopped arriving for %g s (train.actor_timeout_s): "
                  "it died or hangs",
                  e.source, e.waited_s);
    lost(what);
  };

  double last_report = -1e9;
  std::int64_t last_sync = updates();
  try {
    while (env_steps_ < config_.train.total_env_steps && !stop.load()) {
      if (config_.train.max_wall_s > 0 && nowSeconds() - start_wall_ > config_.train.max_wall_s) break;
      bool worked = false;
      int from = 0;
      for (int k = 0; k < 64 && env_steps_ < config_.train.total_env_steps && c.poll(distributed::kEpisode, msg, &from);
           ++k) {
        last_seen[static_cast<std::size_t>(from)] = nowSeconds();
        ingest(msg, from);
        worked = true;
      }
      heartbeats();
      // One update at a time, so that episodes keep coming in between: the replay ratio
      // train.updates_per_step is an upper bound the learner keeps when it is fast enough.
      if (update_debt_ >= 1.0 && agent_->canUpdate()) {
        rl::setThreads(config_.train.threads);
        dqnUpdate();
        worked = true;
      }
      if (updates() - last_sync >= config_.train.sync_every) {
        // An actor still taking the previous weights gets the next ones.
        std::vector<std::uint8_t> weights;
        for (int r = 1; r < c.size(); ++r) {
          if (!c.idle(r)) continue;
          if (weights.empty()) weights = weightsMessage(0);
          c.isend(r, distributed::kWeights, weights);
        }
        last_sync = updates();
      }
      // The learner's own work: the actors' silence meanwhile does not count.
      if (evaluateAndCheckpointWhenDue()) {
        heartbeats();
        std::fill(last_seen.begin(), last_seen.end(), nowSeconds());
      }
      if (const int r = silentRank()) {
        char what[160];
        std::snprintf(what, sizeof what,
                      "actor rank %d sent nothing for %g s (train.actor_timeout_s): it died or hangs", r, timeout);
        lost(what);
      }
      const double now = nowSeconds();
      if (report && now - last_report >= report_every_s) {
        report(progressSince(steps_at_start));
        last_report = now;
      }
      if (!worked) std::this_thread::sleep_for(std::chrono::microseconds(200));
    }
  } catch (const distributed::Abandoned& e) {
    abandoned(e);
  }

  // A signal: mpirun sends SIGTERM to every rank when one dies or it is interrupted, and
  // SIGKILL soon after (odls_base_sigkill_timeout): the checkpoint first, and no goodbyes.
  if (stop.load()) {
    writeCheckpoint();
    return;
  }
  // Stop every actor; episodes still on their way are dropped (they are past the budget or
  // the stop). An actor that does not answer is named.
  for (int r = 1; r < c.size(); ++r) c.isend(r, distributed::kStop, {});
  std::vector<bool> done(static_cast<std::size_t>(c.size()), false);
  done[0] = true;
  const double since = nowSeconds();
  for (;;) {
    int from = 0;
    try {
      while (c.poll(distributed::kEpisode, msg, &from)) {
      }
      heartbeats();
      while (c.poll(distributed::kDone, msg, &from)) done[static_cast<std::size_t>(from)] = true;
    } catch (const distributed::Abandoned& e) {
      abandoned(e);
      writeCheckpoint();  // a signal meanwhile
      return;
    }
    const auto missing = std::find(done.begin(), done.end(), false);
    if (missing == done.end()) break;
    if (nowSeconds() - since > timeout) {
      lost("actor rank " + std::to_string(missing - done.begin()) + " did not stop within train.actor_timeout_s");
    }
    std::this_thread::sleep_for(std::chrono::microseconds(200));
  }
  if (!c.wait(timeout)) lost("an actor did not take the learner's last messages within train.actor_timeout_s");
  finishRun(steps_at_start, report);
}

}  // namespace drqn::nav
