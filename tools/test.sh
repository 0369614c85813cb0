#!/usr/bin/env bash
# Runs the whole drqn test suite: sets up and builds (tools/setup.sh --no-run), then ctest.
#
#   bash tools/test.sh              the test suite on the Release build in build/
#   bash tools/test.sh --sanitize   the unit tests on an ASan+UBSan build in build-sanitize/,
#                                   warnings as errors, the rl module without -march=native,
#                                   without the ROS node (its tests are not unit tests)
set -euo pipefail

root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
mode=release
for arg in "$@"; do
  case $arg in
    --sanitize) mode=sanitize ;;
    -h|--help) sed -n '2,7p' "${BASH_SOURCE[0]}" | sed 's/^# \{0,1\}//'; exit 0 ;;
    *) echo "test.sh: unknown option '$arg' (try --help)" >&2; exit 2 ;;
  esac
done

if [ $mode = sanitize ]; then
  export DRQN_BUILD_DIR=$root/build-sanitize
  export DRQN_CMAKE_ARGS="-DCMAKE_BUILD_TYPE=RelWithDebInfo -DDRQN_SANITIZE=ON -DDRQN_WERROR=ON -DDRQN_NATIVE=OFF -DDRQN_BUILD_BENCH=OFF -DDRQN_ROS=OFF"
  bash "$root/tools/setup.sh" --no-run
  ASAN_OPTIONS=detect_leaks=0 UBSAN_OPTIONS=print_stacktrace=1 \
    ctest --test-dir "$DRQN_BUILD_DIR" --output-on-failure -j "$(nproc)" -L unit
else
  bash "$root/tools/setup.sh" --no-run
  ctest --test-dir "${DRQN_BUILD_DIR:-$root/build}" --output-on-failure -j "$(nproc)"
fi
