#!/usr/bin/env bash
# Builds the Debian package from a configured build folder, extracts it into a scratch folder,
# runs the extracted programs from there (marionette-cli on a bundled robot, the editor headless
# on its installed sample project, which it finds from its own folder) and checks that every
# declared dependency is a Debian package that exists. Usage: packaging/check-deb.sh BUILD_DIR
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

# the extracted editor, headless and with a fresh home, finds its installed sample project
editor="$scratch/root/usr/bin/marionette"
if [ -x "$editor" ]; then
  sample="$scratch/root/usr/share/marionette/projects/kid_wave.marionette"
  [ -f "$sample" ] || { echo "check-deb: the sample project is missing from the package" >&2; exit 1; }
  mkdir -p "$scratch/home"
  shot=$(cd "$scratch/home" && env -u DISPLAY -u WAYLAND_DISPLAY -u XDG_CONFIG_HOME -u XDG_DATA_HOME -u XDG_CACHE_HOME \
           HOME="$scratch/home" QT_QPA_PLATFORM=offscreen "$editor" --screenshot "$scratch/editor.png" --size 640x400) ||
    { echo "check-deb: the extracted editor could not take a screenshot" >&2; exit 1; }
  echo "check-deb: $shot"
  grep -qF " of $(realpath "$sample")" <<<"$shot" ||
    { echo "check-deb: the extracted editor did not open the installed sample project $sample" >&2; exit 1; }
  [ "$(head -c 8 "$scratch/editor.png" | od -An -tx1 | tr -d ' \n')" = 89504e470d0a1a0a ] ||
    { echo "check-deb: the extracted editor did not write a PNG" >&2; exit 1; }
  echo "check-deb: the extracted editor opened the installed sample project and wrote a screenshot"
fi

depends=$(dpkg-deb -f "$deb" Depends)
echo "check-deb: Depends: $depends"
[ -n "$depends" ] || { echo "check-deb: the package declares no dependencies" >&2; exit 1; }
# the self-collision model's libraries (FCL for distances, qhull for hulls)
for library in libfcl libqhull-r; do
  grep -q "$library" <<<"$depends" || { echo "check-deb: the package does not depend on $library" >&2; exit 1; }
done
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
