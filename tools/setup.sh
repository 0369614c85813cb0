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
  # The main job: the point-cloud pipeline, the project's filters beside PCL's, on the
  # synthetic Kinect-like frame and on a real Kinect v1 frame (both in the camera frame).
  out=$(mktemp -d /tmp/drqn-main.XXXXXX)
  for sample in kinect_like.pcd kinect_like_80x60.pcd kinect/five_people.pcd; do
    echo "== $sample (robot frame, voxel 0.05 m -> SOR k=50 1.0σ -> height ≤ 1.35 m)"
    for impl in drqn pcl; do
      flag=""
      [ $impl = pcl ] && flag=--reference-pcl
      printf '%-5s ' "$impl"
      "$build_dir/tools/drqn-filter" --camera-frame --timing --repeat 5 $flag \
        "$root/data/samples/$sample" "$out/$impl.pcd" 2>&1 | tr '\n' ' '
      echo
    done
    cmp -s "$out/drqn.pcd" "$out/pcl.pcd" && echo "      identical output files" ||
      echo "      outputs differ in bytes (same points within 1e-5: see the tests)"
  done
  rm -rf "$out"
fi
