/// @file sharded_eval.cpp  Episode results as messages, and the sharded evaluation.
#include "drqn/nav/distributed/sharded_eval.hpp"

#include "drqn/sim/scenario.hpp"

#include <stdexcept>

namespace drqn::nav::distributed {

std::vector<std::uint8_t> packResults(const std::vector<EpisodeResult>& results) {
  Writer w;
  w.put<std::uint64_t>(results.size());
  for (const EpisodeResult& r : results) {
    w.put(r.seed);
    w.put<std::uint8_t>(r.success), w.put<std::uint8_t>(r.collision), w.put<std::uint8_t>(r.timeout);
    w.put<std::int32_t>(r.steps);
    w.put(r.episode_return), w.put(r.time_s), w.put(r.sum_abs_dw);
    w.putString(sim::toYaml(r.scenario));
    w.putArray(r.trajectory.data(), r.trajectory.size());
    std::vector<std::int32_t> actions(r.actions.begin(), r.actions.end());
    w.putArray(actions.data(), actions.size());
    w.putArray(r.drivers.data(), r.drivers.size());
    w.put<std::uint8_t>(r.cause.has_value());
    if (r.cause) {
      w.put<std::int32_t>(r.cause->obstacle);
      w.putString(r.cause->type);
      w.put<std::uint8_t>(r.cause->elevated);
      w.put<std::uint8_t>(static_cast<std::uint8_t>(r.cause->map));
    }
    w.put(r.perception.cells);
    w.put(r.perception.collisions);
    w.put(r.agreement.steps), w.put(r.agreement.agreed), w.put(r.agreement.near);
  }
  return std::move(w.bytes);
}

std::vector<EpisodeResult> unpackResults(const std::vector<std::uint8_t>& bytes) {
  Reader rd(bytes);
  const auto n = rd.get<std::uint64_t>();
  if (n > bytes.size()) throw std::runtime_error("results message: damaged");
  std::vector<EpisodeResult> out(n);
  for (EpisodeResult& r : out) {
    r.seed = rd.get<std::uint64_t>();
    r.success = rd.get<std::uint8_t>() != 0, r.collision = rd.get<std::uint8_t>() != 0;
    r.timeout = rd.get<std::uint8_t>() != 0;
    r.steps = rd.get<std::int32_t>();
    r.episode_return = rd.get<double>(), r.time_s = rd.get<double>(), r.sum_abs_dw = rd.get<double>();
    r.scenario = sim::parseScenario(rd.getString(), "results message");
    r.trajectory = rd.getArray<sim::Pose2D>();
    const auto actions = rd.getArray<std::int32_t>();
    r.actions.assign(actions.begin(), actions.end());
    r.drivers = rd.getArray<Driver>();
    if (rd.get<std::uint8_t>()) {
      CollisionCause c;
      c.obstacle = rd.get<std::int32_t>();
      c.type = rd.getString();
      c.elevated = rd.get<std::uint8_t>() != 0;
      c.map = static_cast<CollisionCause::Map>(rd.get<std::uint8_t>());
      r.cause = c;
    }
    r.perception.cells = rd.get<decltype(r.perception.cells)>();
    r.perception.collisions = rd.get<decltype(r.perception.collisions)>();
    r.agreement.steps = rd.get<decltype(r.agreement.steps)>();
    r.agreement.agreed = rd.get<decltype(r.agreement.agreed)>();
    r.agreement.near = rd.get<decltype(r.agreement.near)>();
  }
  if (!rd.atEnd()) throw std::runtime_error("results message: longer than its contents");
  return out;
}

std::vector<EpisodeResult> runEpisodesSharded(Comm& comm, const sim::EnvConfig& env, const Policy& policy,
                                              EvalOptions options) {
  options.shard = comm.rank();
  options.shards = comm.size();
  std::vector<EpisodeResult> results = runEpisodes(env, policy, options);
  if (!comm.distributed()) return results;
  if (comm.rank() != 0) {
    std::vector<EpisodeResult> mine;
    for (int i = comm.rank(); i < options.episodes; i += comm.size()) mine.push_back(std::move(results[i]));
    comm.send(0, kResults, packResults(mine));
    return {};
  }
  std::vector<std::uint8_t> bytes;
  for (int r = 1; r < comm.size(); ++r) {
    comm.receive(kResults, bytes, nullptr, r);
    std::vector<EpisodeResult> theirs = unpackResults(bytes);
    std::size_t k = 0;
    for (int i = r; i < options.episodes; i += comm.size(), ++k) {
      if (k >= theirs.size()) throw std::runtime_error("results of rank " + std::to_string(r) + ": too few episodes");
      results[i] = std::move(theirs[k]);
    }
    if (k != theirs.size()) throw std::runtime_error("results of rank " + std::to_string(r) + ": too many episodes");
  }
  return results;
}

}  // namespace drqn::nav::distributed
