/// @file sharded_eval.hpp  drqn-eval's episodes sharded over the ranks of an MPI run.
#pragma once

#include "drqn/nav/distributed/comm.hpp"
#include "drqn/nav/eval/evaluate.hpp"

#include <cstdint>
#include <vector>

namespace drqn::nav::distributed {

/// Packs episode results (every field, the scenario as its exact YAML) for a message.
std::vector<std::uint8_t> packResults(const std::vector<EpisodeResult>& results);
/// The inverse of packResults; throws std::runtime_error for a damaged message.
std::vector<EpisodeResult> unpackResults(const std::vector<std::uint8_t>& bytes);

/// runEpisodes with the episodes dealt over the ranks by index (rank r runs the episodes
/// i ≡ r mod size, options.shard/shards are set here). Rank 0 receives the others' results
/// and returns every episode in order, exactly what runEpisodes returns in one process; the
/// other ranks return an empty vector. Every rank must call it with the same arguments.
std::vector<EpisodeResult> runEpisodesSharded(Comm& comm, const sim::EnvConfig& env, const Policy& policy,
                                              EvalOptions options);

}  // namespace drqn::nav::distributed
