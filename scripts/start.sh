#!/usr/bin/env bash
# Installs what Marionette needs, builds it and starts it on the bundled humanoid.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install-deps.sh
bash scripts/build.sh
build_dir=${MARIONETTE_BUILD_DIR:-build}
echo
echo "Marionette is built. The bundled humanoid, as marionette-cli sees it:"
echo
exec "$build_dir/app/marionette-cli" info robots/kid/kid.urdf
