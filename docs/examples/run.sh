#!/usr/bin/env bash
# Installs the built tree into a scratch prefix, then builds every example under docs/examples
# against it with find_package(drqn) and runs it. Usage: run.sh BUILD_DIR
set -euo pipefail
build=$(cd "$1" && pwd)
here=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
prefix=$build/examples-install
rm -rf "$prefix" "$build/examples-build"
cmake --install "$build" --prefix "$prefix" >/dev/null
model=$prefix/share/drqn/models/drqn.bin
test -f "$model" || { echo "run.sh: $model was not installed" >&2; exit 1; }
cmake -S "$here/navigate" -B "$build/examples-build/navigate" -G Ninja -DCMAKE_PREFIX_PATH="$prefix" >/dev/null
cmake --build "$build/examples-build/navigate" >/dev/null
"$build/examples-build/navigate/navigate" "$model"
