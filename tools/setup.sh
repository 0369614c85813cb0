#!/usr/bin/env bash
# drqn set-up for a Debian 12 machine: installs the Debian packages the project needs
# (skipping those already present), configures and builds in build/, then runs the main job.
# Idempotent; quiet on success (only the main job prints). Run as root or with sudo.
#
#   bash tools/setup.sh            install, build, run the main job
#   bash tools/setup.sh --no-run   install and build only
#
# Environment: DRQN_BUILD_DIR (default build/), DRQN_CMAKE_ARGS (extra configure arguments).
set -euo pipefail

root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
build_dir=${DRQN_BUILD_DIR:-$root/build}
run_main=1
for arg in "$@"; do
  case $arg in
    --no-run) run_main=0 ;;
    -h|--help) sed -n '2,10p' "${BASH_SOURCE[0]}" | sed 's/^# \{0,1\}//'; exit 0 ;;
    *) echo "setup.sh: unknown option '$arg' (try --help)" >&2; exit 2 ;;
  esac
done

packages=(
  cmake ninja-build g++ pkg-config git
  libeigen3-dev libpcl-dev libopencv-dev libbullet-dev libyaml-cpp-dev libcli11-dev
  libgtest-dev libgmock-dev libbenchmark-dev
  # Open MPI for the scale-out (mpirun drqn-train / drqn-eval, docs/scale-out.md)
  libopenmpi-dev openmpi-bin
  # ROS 1 (Noetic, as Debian packages it) for ros/: roscpp and the messages; roscore/roslaunch for its tests
  libroscpp-dev libsensor-msgs-dev libgeometry-msgs-dev libnav-msgs-dev python3-roslaunch
)

log=$(mktemp /tmp/drqn-setup.XXXXXX.log)
trap 'rm -f "$log"' EXIT
fail() {
  echo "setup.sh: $1 failed; its log:" >&2
  tail -n 60 "$log" >&2
  exit 1
}

missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if ((${#missing[@]})); then
  sudo=""
  [ "$(id -u)" -eq 0 ] || sudo=sudo
  $sudo apt-get update -qq >"$log" 2>&1 || fail "apt-get update"
  DEBIAN_FRONTEND=noninteractive $sudo apt-get install -y -qq "${missing[@]}" >>"$log" 2>&1 ||
    fail "apt-get install ${missing[*]}"
fi

if [ ! -f "$build_dir/CMakeCache.txt" ]; then
  # shellcheck disable=SC2086
  cmake -S "$root" -B "$build_dir" -G Ninja -DCMAKE_BUILD_TYPE=Release ${DRQN_CMAKE_ARGS:-} \
    >"$log" 2>&1 || fail "cmake configure"
fi
cmake --build "$build_dir" -j "$(nproc)" >"$log" 2>&1 || fail "build"

if ((run_main)); then
  # The main job: the shipped DRQN model (data/models/drqn.bin, one drqn-train command: docs/training.md)
  # alone, its greedy action every step with nothing between it and the wheels (--controller none),
  # on the three scenario families, 200 episodes each (seeds 0-199, the same episodes for every
  # method), with the paper's metrics. The hybrid preset's command is in the README beside it.
  model=$root/data/models/drqn.bin
  echo "drqn: evaluating $(basename "$model"), the network alone (--controller none), on random (final curriculum level), office-like and coffee-like scenarios"
  "$build_dir/tools/drqn-eval" --model "$model" --controller none --scenario all --episodes "${DRQN_EPISODES:-200}" \
    --json "$build_dir/eval-main.json" --quiet
  echo "metrics as JSON: $build_dir/eval-main.json (pictures: add --trajectories DIR to drqn-eval)"
fi
