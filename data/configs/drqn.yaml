# The configuration of the shipped model, data/models/drqn.bin: drqn-oracle-commit.yaml, the
# network alone taught by the committing seen-route oracle, one command of 1 000 000 steps on
# one thread, 49 minutes on the 2-core machine (docs/training.md, "A teacher that commits to a
# turn"; data/models/README.md). The main job's model, drqn-2h.bin, is cpu-2h.yaml's.
inherit: drqn-oracle-commit.yaml
