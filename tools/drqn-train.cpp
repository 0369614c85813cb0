// drqn-train: trains the double (dueling) DRQN — or a DQN baseline — with curriculum learning
// in the simulator, from one YAML configuration.
#include "drqn/core/files.hpp"
#include "drqn/nav/distributed/comm.hpp"
#include "drqn/nav/train/trainer.hpp"
#include "drqn/version.hpp"

#include "common/cli_checks.hpp"

#include <CLI/CLI.hpp>
#include <yaml-cpp/yaml.h>

#include <atomic>
#include <cmath>
#include <csignal>
#include <cstdlib>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <unistd.h>

namespace {

std::atomic<bool> g_stop{false};
void onSignal(int) { g_stop = true; }

std::string clock(double s) {
  if (!(s >= 0) || s > 1e7) return "--:--";
  char buf[32];
  const int t = static_cast<int>(s);
  std::snprintf(buf, sizeof buf, "%d:%02d:%02d", t / 3600, (t / 60) % 60, t % 60);
  return buf;
}

}  // namespace

int main(int argc, char** argv) {
  using namespace drqn;
  // Under mpirun / srun: rank 0 learns and writes DIR, the other ranks act (docs/scale-out.md).
  nav::distributed::Comm comm(&argc, &argv);
  CLI::App app{"drqn-train: curriculum training of the double, dueling DRQN (or a DQN baseline).\n"
               "Writes DIR/config.yaml, log.csv, eval.csv, curve.png, model.bin (best held-out\n"
               "evaluation) and checkpoint.bin (+ trainer_state.yaml) for --resume. Ctrl-C writes a\n"
               "checkpoint before it stops. Under `mpirun -np N` rank 0 is the learner and ranks\n"
               "1..N-1 are actors (docs/scale-out.md)."};
  app.set_version_flag("--version", DRQN_VERSION_STRING);
  std::string config_path, out_dir, init_model;
  bool resume = false, no_curriculum = false, quiet = false;
  std::uint64_t seed = 0;
  int threads = 0;
  std::int64_t total_steps = 0;
  double max_wall_s = -1;
  app.add_option("--config", config_path, "training configuration (data/configs/*.yaml)")->required();
  auto* out_opt = app.add_option("--out", out_dir, "output directory (required unless --print-config)");
  bool print_config = false;
  app.add_flag("--print-config", print_config,
               "print the resolved configuration (inherit: merged, overrides applied) as YAML and exit");
  app.add_flag("--resume", resume, "continue the run in --out from its last checkpoint");
  auto* seed_opt = app.add_option("--seed", seed, "override the configuration's seed")->check(drqn::tools::wholeNumber());
  app.add_option("--threads", threads, "override train.threads")->check(drqn::tools::atLeast(1));
  app.add_option("--total-steps", total_steps, "override train.total_env_steps (a budget in environment steps)")
      ->check(drqn::tools::atLeast(1));
  app.add_option("--max-wall-s", max_wall_s, "override train.max_wall_s (seconds of this invocation; 0: no limit)")
      ->check(drqn::tools::atLeast(0));
  app.add_option("--init", init_model, "override train.init_model: start the networks from this model file (fine-tuning)")
      ->check(CLI::ExistingFile);
  app.add_flag("--no-curriculum", no_curriculum, "train on the final level from the start (ablation)");
  app.add_flag("--quiet", quiet, "no progress output");
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    if (comm.rank() != 0) return e.get_exit_code();  // rank 0 prints it
    return app.exit(e);
  }
  const bool learner = comm.rank() == 0;
  if (!learner) quiet = true;
  namespace fs = std::filesystem;
  bool created_out = false, started = false;
  try {
    nav::TrainConfig config = nav::TrainConfig::load(config_path);
    if (*seed_opt) config.seed = config.agent.seed = seed;
    if (threads > 0) config.train.threads = threads;
    if (total_steps > 0) config.train.total_env_steps = total_steps;
    if (max_wall_s >= 0) config.train.max_wall_s = max_wall_s;
    if (!init_model.empty()) config.train.init_model = init_model;
    if (no_curriculum) {
      config.curriculum.enabled = false;
      config.env.scenario.level = config.env.scenario.random.finalLevel();
    }
    config.validate();
    if (print_config) {
      if (learner) std::cout << YAML::Dump(config.toYaml()) << "\n";
      return 0;
    }
    if (!*out_opt) throw nav::Error("--out is required");
    if (!resume && learner) {
      // A new run writes these files into DIR: none of them may be one of its inputs.
      const std::vector<core::NamedPath> inputs{
          {"--config", config_path}, {"train.init_model", config.train.init_model}, {"train.teacher", config.train.teacher}};
      for (const char* name : {"config.yaml", "log.csv", "eval.csv", "curve.png", "model.bin", "checkpoint.bin",
                               "trainer_state.yaml"}) {
        core::refuseInputAsOutput({"--out's " + std::string(name), (fs::path(out_dir) / name).string()}, inputs);
      }
    }
    created_out = learner && !fs::exists(out_dir);
    nav::Trainer trainer(config, out_dir, resume, &comm);
    started = true;
    if (learner) {  // an actor ends on the signal: the learner holds everything to keep
      std::signal(SIGINT, onSignal);
      std::signal(SIGTERM, onSignal);
    }
    const bool tty = !quiet && ::isatty(2);
    double last_line = -1e9;
    trainer.run(g_stop, [&](const nav::Progress& p) {
      if (quiet) return;
      const double frac = static_cast<double>(p.env_steps) / static_cast<double>(p.total_env_steps);
      const double eta = p.steps_per_s > 0 ? (p.total_env_steps - p.env_steps) / p.steps_per_s : -1;
      char best[32] = "-";
      if (p.best_eval_success >= 0) std::snprintf(best, sizeof best, "%.0f%%", 100 * p.best_eval_success);
      char fit[32] = "";  // the greedy action's agreement with the teacher's labels in recent updates
      if (!std::isnan(p.teacher_fit)) std::snprintf(fit, sizeof fit, " fit %.0f%%", 100 * p.teacher_fit);
      if (tty) {
        const int width = 24, filled = static_cast<int>(frac * width);
        std::fprintf(stderr, "\r[%.*s%*s] %5.1f%% %lld/%lld steps  ep %lld  L%d  SR %3.0f%%  eps %.2f  loss %.3g%s  "
                     "eval %s  %.0f st/s  ETA %s ",
                     filled, "########################", width - filled, "", 100 * frac,
                     static_cast<long long>(p.env_steps), static_cast<long long>(p.total_env_steps),
                     static_cast<long long>(p.episodes), p.level, 100 * p.recent_success, p.epsilon, p.loss,
                     fit, best, p.steps_per_s, clock(eta).c_str());
      } else if (p.wall_s - last_line >= 30 || p.env_steps >= p.total_env_steps) {
        std::fprintf(stderr, "steps %lld/%lld (%.1f%%) episodes %lld updates %lld level %d SR %.0f%% eps %.2f "
                     "loss %.3g%s best-eval %s %.0f steps/s wall %s ETA %s\n",
                     static_cast<long long>(p.env_steps), static_cast<long long>(p.total_env_steps), 100 * frac,
                     static_cast<long long>(p.episodes), static_cast<long long>(p.updates), p.level,
                     100 * p.recent_success, p.epsilon, p.loss, fit, best, p.steps_per_s, clock(p.wall_s).c_str(),
                     clock(eta).c_str());
        last_line = p.wall_s;
      }
    });
    if (tty) std::fprintf(stderr, "\n");
    if (!learner) return 0;
    const auto p = trainer.progress();
    const char* how = p.env_steps >= p.total_env_steps ? "finished"
                      : g_stop ? "interrupted (checkpoint written)"
                               : "stopped at train.max_wall_s (checkpoint written; --resume continues)";
    std::fprintf(stderr, "%s after %lld environment steps, %lld episodes, %lld updates, level %d, wall %s: %s\n",
                 how, static_cast<long long>(p.env_steps),
                 static_cast<long long>(p.episodes), static_cast<long long>(p.updates), p.level,
                 clock(p.wall_s).c_str(), out_dir.c_str());
    if (g_stop && comm.distributed()) {
      // mpirun is ending the run (a lost rank or an interrupt): the actors are gone, so MPI's
      // finalisation would wait for them.
      std::fflush(stderr);
      std::_Exit(1);
    }
  } catch (const std::exception& e) {
    // A run that could not start (a bad init_model, an impossible architecture) leaves no folder.
    std::error_code ec;
    if (created_out && !started) fs::remove_all(out_dir, ec);
    if (comm.distributed()) {
      // One rank's failure ends the run: the others would wait for it for ever.
      std::fprintf(stderr, "\ndrqn-train (%s): %s\n", comm.name().c_str(), e.what());
      std::fflush(stderr);
      comm.abort(1);
    }
    std::fprintf(stderr, "\ndrqn-train: %s\n", e.what());
    return 1;
  }
  return 0;
}
