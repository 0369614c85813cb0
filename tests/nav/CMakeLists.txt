drqn_test(test_nav SOURCES test_controller.cpp test_evaluate.cpp test_collision.cpp test_perception_report.cpp test_shield.cpp test_waypoint.cpp test_recovery.cpp test_scan.cpp test_oracle.cpp test_distributed.cpp test_plot.cpp DEPS drqn::nav)
drqn_test(test_dwa SOURCES test_dwa.cpp DEPS drqn::nav)
drqn_test(test_nav_configs SOURCES test_configs.cpp DEPS drqn::nav)
# Training runs of seconds to a minute: outside the sanitizer job's unit label.
drqn_test(test_nav_train SOURCES test_trainer.cpp DEPS drqn::nav LABELS slow)
drqn_test(test_nav_baselines SOURCES test_baselines.cpp DEPS drqn::nav LABELS slow)
# drqn::Navigator: equality with the closed-loop environment, bad and real-world input, faults.
drqn_test(test_navigator SOURCES test_navigator.cpp test_navigator_input.cpp test_navigator_faults.cpp DEPS drqn::nav)
# Bounded fuzzing (a few seconds each, fixed seeds) of the recording's CSV readers and of PCD frames.
drqn_test(test_recording_fuzz SOURCES test_recording_fuzz.cpp DEPS drqn::nav)
# tools/compare.sh end to end on a tiny budget: training, evaluation, tables and curves.
if(TARGET drqn-train AND TARGET drqn-eval AND TARGET drqn-plot)
  set(compare_dir ${PROJECT_BINARY_DIR}/test-compare)
  add_test(NAME compare_script
           COMMAND bash -c "rm -rf '${compare_dir}' && bash '${PROJECT_SOURCE_DIR}/tools/compare.sh' --out '${compare_dir}' --build '${PROJECT_BINARY_DIR}' --steps 64 --eval-episodes 1 --episodes 1 dqn3 ppo3 drqn-2d dwa && grep -q '2D-input DRQN' '${compare_dir}/comparison.md' && test -s '${compare_dir}/fig4_methods.png'")
  set_tests_properties(compare_script PROPERTIES LABELS slow TIMEOUT 900)
  # Without --budget every method gets the steps of the DRQN run in OUT/drqn (here a stand-in
  # state file of 48 steps), whatever its configuration's total_env_steps.
  set(budget_dir ${PROJECT_BINARY_DIR}/test-compare-budget)
  add_test(NAME compare_budget
           COMMAND bash -c "rm -rf '${budget_dir}' && mkdir -p '${budget_dir}/drqn' && echo 'env_steps: 48' > '${budget_dir}/drqn/trainer_state.yaml' && bash '${PROJECT_SOURCE_DIR}/tools/compare.sh' --out '${budget_dir}' --build '${PROJECT_BINARY_DIR}' --episodes 1 drqn-no-lstm 2> '${budget_dir}.log' && grep -q 'budget: 48 ' '${budget_dir}.log' && grep -qx 'env_steps: 48' '${budget_dir}/drqn-no-lstm/trainer_state.yaml' && test -s '${budget_dir}/drqn-no-lstm/scenarios.json'")
  set_tests_properties(compare_budget PROPERTIES LABELS slow TIMEOUT 900)
endif()
# drqn-eval with the hybrid preset on its model, drqn-2h.bin (two episodes): the banner names every
# part of the stack; and the controller's errors: an unknown preset, section or key.
if(TARGET drqn-eval)
  set(eval_dir ${PROJECT_BINARY_DIR}/test-eval-recovery)
  set(eval_cmd "'$<TARGET_FILE:drqn-eval>' --model '${PROJECT_SOURCE_DIR}/data/models/drqn.bin' --scenario office --episodes 1")
  add_test(NAME eval_recovery
           COMMAND bash -c "rm -rf '${eval_dir}' && mkdir -p '${eval_dir}' && '$<TARGET_FILE:drqn-eval>' --model '${PROJECT_SOURCE_DIR}/data/models/drqn-2h.bin' --controller hybrid --scenario office --episodes 2 --json '${eval_dir}/eval.json' --quiet > '${eval_dir}/out.txt' && grep -qx 'controller: hybrid' '${eval_dir}/out.txt' && grep -qx 'camera: 80x60, 57 x 43 deg, 0.8-4 m, 0.6 m high, pitched 5 deg down' '${eval_dir}/out.txt' && grep -q 'waypoints: lookahead 1 m, inflation 0.225 m, clearance cost 4 over 0.3 m, unknown cost 1, episode map at 0.05 m, start shadow 0.8 m, unknown edge 0.15 m)' '${eval_dir}/out.txt' && grep -q 'recovery: dwa after 25 steps without 0.3 m of progress, 15 steps' '${eval_dir}/out.txt' && grep -q 'outlier rescue: 2 voxels within 0.075 m' '${eval_dir}/out.txt' && grep -q 'start scan: 360 deg, then to the goal' '${eval_dir}/out.txt' && grep -q 'steps of the start scan: office' '${eval_dir}/out.txt' && grep -q 'office: policy .* m/s (.* steps) .*tracker .* m/s' '${eval_dir}/out.txt' && grep -q 'passage tracker: path within 0.55 m of an obstacle in the next 2 m, lookahead 0.3 m, 0.6 m/s' '${eval_dir}/out.txt' && grep -q 'steps driven by the passage tracker / the recovery fallback: office' '${eval_dir}/out.txt' && grep -q success_rate '${eval_dir}/eval.json' && ! ${eval_cmd} --controller hybird 2> '${eval_dir}/err.txt' && grep -q \"preset 'hybird' does not exist\" '${eval_dir}/err.txt' && ! ${eval_cmd} --controller hybrid --set planner.inflatoin=0.3 2> '${eval_dir}/err2.txt' && grep -q \"unknown key 'inflatoin'\" '${eval_dir}/err2.txt' && ! ${eval_cmd} --set tracker.enabled=true 2> '${eval_dir}/err3.txt' && grep -q 'tracker.enabled needs planner.enabled' '${eval_dir}/err3.txt' && ! ${eval_cmd} --set env.camera.mount.pich=5 2> '${eval_dir}/err4.txt' && grep -q \"unknown key 'pich'\" '${eval_dir}/err4.txt' && ! ${eval_cmd} --set scan.turn=900 2> '${eval_dir}/err5.txt' && grep -q 'turn = 900' '${eval_dir}/err5.txt'")
  set_tests_properties(eval_recovery PROPERTIES LABELS unit TIMEOUT 300)
  # --controller hybrid reproduces the metrics of the stack it names exactly: its JSON on five episodes per
  # family, recorded with the flags the preset replaced (tests/data/eval-hybrid-5.json).
  set(hybrid_dir ${PROJECT_BINARY_DIR}/test-eval-hybrid)
  add_test(NAME eval_hybrid_json
           COMMAND bash -c "rm -rf '${hybrid_dir}' && mkdir -p '${hybrid_dir}' && '$<TARGET_FILE:drqn-eval>' --model '${PROJECT_SOURCE_DIR}/data/models/drqn-2h.bin' --controller hybrid --scenario all --episodes 5 --json '${hybrid_dir}/eval.json' --quiet > /dev/null && cmp '${hybrid_dir}/eval.json' '${PROJECT_SOURCE_DIR}/tests/data/eval-hybrid-5.json'")
  set_tests_properties(eval_hybrid_json PROPERTIES LABELS unit TIMEOUT 600)
  # --failures: the header, and every failed episode's row ending in the distance left to the goal
  # (the straight-to-goal policy on random seeds 0-7: all eight collide).
  set(failures_dir ${PROJECT_BINARY_DIR}/test-eval-failures)
  add_test(NAME eval_failures_csv
           COMMAND bash -c "rm -rf '${failures_dir}' && mkdir -p '${failures_dir}' && '$<TARGET_FILE:drqn-eval>' --policy greedy --scenario random --episodes 8 --failures '${failures_dir}/f.csv' --quiet > /dev/null && head -n 1 '${failures_dir}/f.csv' | grep -qx 'scenario,seed,outcome,steps,obstacle,type,elevated,costmap,driver,fallback_steps,tracker_steps,goal_distance_m' && test $(tail -n +2 '${failures_dir}/f.csv' | wc -l) -eq 8 && ! tail -n +2 '${failures_dir}/f.csv' | grep -vqE '^random,[0-9]+,(collision|timeout),.*,[0-9]+[.][0-9]{3}$'")
  set_tests_properties(eval_failures_csv PROPERTIES LABELS unit TIMEOUT 300)
  # --set env.*: the default pitch given explicitly changes nothing, another pitch changes what the
  # camera sees (random seeds 0-1 with the shipped model).
  set(mount_dir ${PROJECT_BINARY_DIR}/test-eval-mount)
  set(mount_eval "'$<TARGET_FILE:drqn-eval>' --model '${PROJECT_SOURCE_DIR}/data/models/drqn.bin' --controller none --scenario random --episodes 2 --quiet")
  add_test(NAME eval_mount
           COMMAND bash -c "rm -rf '${mount_dir}' && mkdir -p '${mount_dir}' && ${mount_eval} --json '${mount_dir}/default.json' > /dev/null && ${mount_eval} --set env.camera.mount.pitch=5 --json '${mount_dir}/same.json' > /dev/null && ${mount_eval} --set env.camera.mount.pitch=0 --json '${mount_dir}/level.json' > /dev/null && cmp -s '${mount_dir}/default.json' '${mount_dir}/same.json' && ! cmp -s '${mount_dir}/default.json' '${mount_dir}/level.json'")
  set_tests_properties(eval_mount PROPERTIES LABELS unit TIMEOUT 300)
endif()
