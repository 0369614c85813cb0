#!/usr/bin/env bash
# drqn-train on a Slurm cluster (docs/scale-out.md): rank 0 learns, the other tasks act.
# A requeued or repeated job resumes from OUT's checkpoint.
#
#   sbatch --ntasks=17 tools/drqn-train.sbatch CONFIG OUT [drqn-train options...]
#
# DRQN_BUILD names the build folder (default: build/ beside this script's folder).
#SBATCH --job-name=drqn-train
#SBATCH --ntasks=17
#SBATCH --cpus-per-task=1
#SBATCH --time=04:00:00
#SBATCH --output=drqn-train-%j.log
#SBATCH --requeue
set -euo pipefail
if [ $# -lt 2 ]; then
  sed -n '4,7p' "$0" | sed 's/^# \{0,1\}//' >&2
  exit 2
fi
config=$1 out=$2
shift 2
here=${SLURM_SUBMIT_DIR:-$(pwd)}
build=${DRQN_BUILD:-$here/build}
train=$build/tools/drqn-train
[ -x "$train" ] || { echo "drqn-train.sbatch: $train not found (set DRQN_BUILD)" >&2; exit 1; }
resume=()
[ -f "$out/checkpoint.bin" ] && resume=(--resume)
# Open MPI's mpirun takes the hosts and the task count from the Slurm allocation; the learner
# gets 30 s after a lost rank's SIGTERM to write its checkpoint.
exec mpirun --mca odls_base_sigkill_timeout 30 -np "${SLURM_NTASKS:-2}" \
  "$train" --config "$config" --out "$out" --threads "${SLURM_CPUS_PER_TASK:-1}" --quiet "${resume[@]}" "$@"
