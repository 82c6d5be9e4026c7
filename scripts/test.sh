#!/usr/bin/env bash
# Installs what Marionette needs, builds it with warnings as errors and runs every test headless.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install-deps.sh
bash scripts/build.sh -DMARIONETTE_WERROR=ON
build_dir=${MARIONETTE_BUILD_DIR:-build}
export QT_QPA_PLATFORM=offscreen
jobs=$(nproc 2>/dev/null || echo 2)
ctest --test-dir "$build_dir" --output-on-failure --parallel "$jobs"
