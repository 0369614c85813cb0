# drqn-oracle-wide.yaml at a quarter of the replay ratio (0.05 updates per environment step, 3.2
# sampled sequences per step, not 12.8): about as many updates per wall-hour, spread over about
# four times the steps, so the student is taught on more rooms and on states of its own more
# recent driving. The hand-over, ε and the margin's fade are stretched to match.
inherit: drqn-oracle-wide.yaml
agent:
  epsilon_decay_steps: 800000
  margin_decay_updates: 60000
train:
  updates_per_step: 0.05
  teacher_steps: 800000
  eval_every: 100000
  checkpoint_every: 100000
  max_wall_s: 7200
