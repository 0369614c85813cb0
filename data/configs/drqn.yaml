# The configuration of the shipped model, data/models/drqn.bin: drqn-oracle-margins.yaml, the
# network alone taught by the committing seen-route oracle with margins graded by its scores,
# one command of 1 000 000 steps on one thread, 70 minutes on the 2-core machine beside other
# work (docs/training.md, "Margins graded by the oracle's scores"; data/models/README.md). The
# main job's model, drqn-2h.bin, is cpu-2h.yaml's.
inherit: drqn-oracle-margins.yaml
