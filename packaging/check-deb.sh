#!/usr/bin/env bash
# Builds the Debian package from a configured build folder, extracts it into a scratch folder,
# runs the extracted programs on a bundled robot and checks that every declared dependency is
# a Debian package that exists. Usage: packaging/check-deb.sh BUILD_DIR
set -euo pipefail
build_dir=$(realpath "${1:?usage: check-deb.sh BUILD_DIR}")
scratch=$(mktemp -d)
trap 'rm -rf "$scratch"' EXIT

(cd "$build_dir" && cpack -G DEB -B "$scratch/out" >"$scratch/cpack.log" 2>&1) || { cat "$scratch/cpack.log"; exit 1; }
deb=$(ls "$scratch"/out/marionette_*.deb)
echo "check-deb: built $(basename "$deb")"

dpkg-deb -x "$deb" "$scratch/root"
cli="$scratch/root/usr/bin/marionette-cli"
robot="$scratch/root/usr/share/marionette/robots/kid/kid.urdf"
[ -x "$cli" ] || { echo "check-deb: marionette-cli is missing from the package" >&2; exit 1; }
[ -f "$robot" ] || { echo "check-deb: the bundled humanoid is missing from the package" >&2; exit 1; }
for file in usr/share/applications/io.github.marionette.desktop usr/share/metainfo/io.github.marionette.metainfo.xml \
            usr/share/icons/hicolor/256x256/apps/io.github.marionette.png usr/share/mime/packages/io.github.marionette.xml; do
  [ -f "$scratch/root/$file" ] || { echo "check-deb: $file is missing from the package" >&2; exit 1; }
done

"$cli" --version
"$cli" info "$robot" --json >"$scratch/info.json"
grep -q '"dof": 20' "$scratch/info.json" || { echo "check-deb: the extracted marionette-cli did not describe the humanoid" >&2; exit 1; }
help=$("$cli" --help)
if grep -q '^  render' <<<"$help"; then
  "$cli" render "$robot" --size 320x240 -o "$scratch/kid.png"
  [ -s "$scratch/kid.png" ] || { echo "check-deb: the extracted marionette-cli rendered nothing" >&2; exit 1; }
  echo "check-deb: the extracted marionette-cli rendered the humanoid"
fi

depends=$(dpkg-deb -f "$deb" Depends)
echo "check-deb: Depends: $depends"
[ -n "$depends" ] || { echo "check-deb: the package declares no dependencies" >&2; exit 1; }
missing=0
for dependency in $(echo "$depends" | tr ',' '\n' | sed -e 's/(.*)//' -e 's/|.*//' -e 's/ //g'); do
  policy=$(apt-cache policy "$dependency")
  if ! grep -q 'Candidate: [0-9]' <<<"$policy"; then
    echo "check-deb: dependency '$dependency' is not a Debian package that exists" >&2
    missing=1
  fi
done
[ "$missing" -eq 0 ]
echo "check-deb: the package installs, runs from its extracted tree and depends only on existing Debian packages"
