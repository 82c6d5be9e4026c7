#!/usr/bin/env bash
# Installs what Marionette needs, builds it and starts the editor on the bundled sample project.
# Without a display it says so and shows the command-line tool on the bundled humanoid instead.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install-deps.sh
bash scripts/build.sh
build_dir=${MARIONETTE_BUILD_DIR:-build}
if [ -n "${DISPLAY:-}" ] || [ -n "${WAYLAND_DISPLAY:-}" ]; then
  echo "Starting the editor on the bundled sample project."
  exec "$build_dir/app/marionette" resources/projects/kid_wave.marionette
fi
echo
echo "No display here (DISPLAY and WAYLAND_DISPLAY are unset), so the editor cannot open a window."
echo "Run 'bash scripts/start.sh' on a desktop, or 'xvfb-run $build_dir/app/marionette', or use"
echo "the command-line tool. The bundled humanoid, as marionette-cli sees it:"
echo
exec "$build_dir/app/marionette-cli" info robots/kid/kid.urdf
