/// @file train_config_keys.hpp  The key tables of a training configuration's sections
/// (internal header of train_config.cpp).
#pragma once

#include "drqn/nav/train/train_config.hpp"

namespace drqn::nav::detail {

// The key tables of the sections: each key once, in the order written, for reading
// (SectionReader), writing (SectionWriter) and the known-key check (keysOf).
struct ArchitectureKeys {
  using Config = rl::NetworkConfig;
  template <class F>
  static void visit(Config& n, F& f) {
    f("lstm_hidden", n.lstm_hidden);
    f("fc", n.fc);
    f("dueling", n.dueling);
    f("unroll", n.unroll);
    f("frames_per_step", n.frames_per_step);
  }
};

struct AgentKeys {
  using Config = rl::DqnConfig;
  template <class F>
  static void visit(Config& a, F& f) {
    f.choice("optimizer", a.optimizer.kind, {{"adam", rl::OptimizerKind::Adam}, {"rmsprop", rl::OptimizerKind::RmsProp}});
    f("learning_rate", a.optimizer.learning_rate);
    f("learning_rate_final", a.learning_rate_final);
    f("learning_rate_decay_updates", a.learning_rate_decay_updates);
    f("gamma", a.gamma);
    f("batch_size", a.batch_size);
    f("replay_capacity", a.replay_capacity);
    f("replay_recent", a.replay_recent);
    f("replay_recent_share", a.replay_recent_share);
    f("target_period", a.target_period);
    f("tau", a.tau);
    f("average_tau", a.average_tau);
    f("epsilon_start", a.epsilon_start);
    f("epsilon_end", a.epsilon_end);
    f("epsilon_decay_steps", a.epsilon_decay_steps);
    f("double_q", a.double_q);
    f.choice("loss", a.loss, {{"huber", rl::LossKind::Huber}, {"mse", rl::LossKind::Mse}});
    f("huber_delta", a.huber_delta);
    f("grad_clip", a.grad_clip);
    f("stored_state", a.stored_state);
    f("burn_in", a.burn_in);
    f("n_step", a.n_step);
    f("margin", a.margin);
    f("margin_weight", a.margin_weight);
    f("margin_weight_final", a.margin_weight_final);
    f("margin_decay_updates", a.margin_decay_updates);
    f("td_weight", a.td_weight);
    f("velocity_shuffle", a.velocity_shuffle);
    f("mirror", a.mirror);
  }
};

struct PpoKeys {
  using Config = PpoTrainConfig;
  template <class F>
  static void visit(Config& p, F& f) {
    auto& pa = p.agent;
    f.choice("optimizer", pa.optimizer.kind, {{"adam", rl::OptimizerKind::Adam}, {"rmsprop", rl::OptimizerKind::RmsProp}});
    f("learning_rate", pa.optimizer.learning_rate);
    f("gamma", pa.gamma);
    f("gae_lambda", pa.lambda);
    f("clip", pa.clip);
    f("value_coef", pa.value_coef);
    f("entropy_coef", pa.entropy_coef);
    f("rollout_steps", p.rollout_steps);
    f("epochs", pa.epochs);
    f("minibatch", pa.minibatch);
    f("grad_clip", pa.grad_clip);
    f("normalize_advantages", pa.normalize_advantages);
  }
};

// train.eval_families, a list, is read and written beside this table.
struct LoopKeys {
  using Config = LoopConfig;
  template <class F>
  static void visit(Config& t, F& f) {
    f("total_env_steps", t.total_env_steps);
    f("num_envs", t.num_envs);
    f("threads", t.threads);
    f("updates_per_step", t.updates_per_step);
    f("learning_starts", t.learning_starts);
    f("eval_every", t.eval_every);
    f("eval_episodes", t.eval_episodes);
    f("eval_level", t.eval_level);
    f("eval_seed", t.eval_seed);
    f("checkpoint_every", t.checkpoint_every);
    f("reward_scale", t.reward_scale);
    f("max_wall_s", t.max_wall_s);
    f("office_share", t.office_share);
    f("coffee_share", t.coffee_share);
    f("mix_after_curriculum", t.mix_after_curriculum);
    f("init_model", t.init_model);
    f("init_model_refilter", t.init_model_refilter);
    f("teacher", t.teacher);
    f("teacher_steps", t.teacher_steps);
    f("teacher_floor", t.teacher_floor);
    f("timeout_replay_steps", t.timeout_replay_steps);
    f("sync_every", t.sync_every);
    f("actor_timeout_s", t.actor_timeout_s);
  }
};

struct CurriculumKeys {
  using Config = CurriculumConfig;
  template <class F>
  static void visit(Config& c, F& f) {
    f("enabled", c.enabled);
    f("start_level", c.start_level);
    f("window", c.window);
    f("threshold", c.threshold);
  }
};

}  // namespace drqn::nav::detail
