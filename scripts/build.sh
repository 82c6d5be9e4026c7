#!/usr/bin/env bash
# Configures and builds Marionette into build/ (Ninja, ccache when present). Extra arguments go
# to the CMake configure step, e.g. -DMARIONETTE_WERROR=ON.
set -euo pipefail
cd "$(dirname "$0")/.."
build_dir=${MARIONETTE_BUILD_DIR:-build}
cmake -S . -B "$build_dir" -G Ninja "$@" >/dev/null
jobs=$(nproc 2>/dev/null || echo 2)
cmake --build "$build_dir" --parallel "$jobs"
