#!/usr/bin/env bash
# Installs the built tree into a scratch prefix, then builds and runs tests/consumer against
# it with find_package(drqn): the filter pipeline alone, and a robot's program through
# drqn::deploy, whose link line must name no Bullet library. Usage: run.sh BUILD_DIR
set -euo pipefail
build=$(cd "$1" && pwd)
here=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
prefix=$build/consumer-install
rm -rf "$prefix" "$build/consumer-build"
cmake --install "$build" --prefix "$prefix" >/dev/null
cmake -S "$here" -B "$build/consumer-build" -G Ninja -DCMAKE_PREFIX_PATH="$prefix" >/dev/null
cmake --build "$build/consumer-build" >/dev/null
"$build/consumer-build/consumer"
link=$(ninja -C "$build/consumer-build" -t commands robot | tail -n 1)
if grep -qi bullet <<<"$link"; then
  echo "run.sh: the robot program (drqn::deploy) links Bullet:" >&2
  tr ' ' '\n' <<<"$link" | grep -i bullet >&2
  exit 1
fi
if ldd "$build/consumer-build/robot" | grep -qi bullet; then
  echo "run.sh: the robot program loads a Bullet library at run time:" >&2
  ldd "$build/consumer-build/robot" | grep -i bullet >&2
  exit 1
fi
echo "robot: link line without Bullet"
"$build/consumer-build/robot" "$here/../../data/models/drqn.bin"
