#!/usr/bin/env bash
# Regenerates the pictures of the guides from the project itself: marionette-cli renders and a
# screenshot of the editor, headless (QT_QPA_PLATFORM=offscreen, OSMesa), and the walk through
# the editor's real window under Xvfb (scripts/walkthrough.sh); no display needed.
#
#   bash scripts/make-doc-pictures.sh [OUT_DIR]
#
# OUT_DIR defaults to docs/images. The programs come from ${MARIONETTE_BUILD_DIR:-build}/app
# (build them first: bash scripts/build.sh). Prints each picture with its size in bytes; the
# doc_pictures test (tests/check-doc-pictures.sh) checks that it still makes every picture.
set -euo pipefail
source_dir=$(cd "$(dirname "$0")/.." && pwd)
build_dir=$(cd "$source_dir" && realpath "${MARIONETTE_BUILD_DIR:-build}") # as scripts/build.sh: relative to the source folder
out_dir=${1:-$source_dir/docs/images}
cli="$build_dir/app/marionette-cli"
editor="$build_dir/app/marionette"
for program in "$cli" "$editor"; do
  [ -x "$program" ] || { echo "make-doc-pictures: $program is missing; build first (bash scripts/build.sh)" >&2; exit 1; }
done
mkdir -p "$out_dir"
out_dir=$(realpath "$out_dir")

# the same pictures whoever runs it: no display, no user settings
scratch=$(mktemp -d)
trap 'rm -rf "$scratch"' EXIT
export QT_QPA_PLATFORM=offscreen HOME="$scratch" XDG_CONFIG_HOME="$scratch/config" XDG_DATA_HOME="$scratch/data"
export XDG_CACHE_HOME="$scratch/cache" XDG_RUNTIME_DIR="$scratch/runtime"
mkdir -p "$XDG_RUNTIME_DIR" && chmod 700 "$XDG_RUNTIME_DIR"
cd "$source_dir"

render() { # NAME ROBOT ARGS...: one 960x540 render
  local name=$1 robot=$2
  shift 2
  "$cli" render "$robot" --size 960x540 "$@" -o "$out_dir/$name.png" >/dev/null
}

# the bundled humanoid from two sides, at its zero pose
render kid-iso robots/kid/kid.urdf --camera iso
render kid-front robots/kid/kid.urdf --camera front
# a pose given joint by joint: a wave with the right arm, knees bent
render kid-pose robots/kid/kid.urdf --camera 30,15,1.1 \
  --pose r_shoulder_pitch=-150deg,r_shoulder_roll=-20deg,r_elbow=-60deg \
  --pose l_hip_pitch=-25deg,l_knee=50deg,l_ankle_pitch=-25deg,r_hip_pitch=-25deg,r_knee=50deg,r_ankle_pitch=-25deg
# the 7-DoF arm, and the loopy rhomboid of the thesis's chapter 6 from above (it is planar)
render arm7 robots/arm7/arm7.urdf --camera iso --pose joint2=40deg,joint4=-70deg,joint6=45deg
render rhomboid robots/rhomboid/rhomboid.urdf --camera top
# one frame of a sample motion, solved from its project: the kick at 3.8 s of playback (frame 114
# at its 30 frames per second)
render kid-kick resources/projects/kid_kick.marionette --clip kick --frames 114:114 --camera -45,8,1.0

# a motion carried over to another robot: the sample's wave at 2.2 s (frame 66 at its 30 frames
# per second) on the kid, and retargeted onto the hand-written biped of the tests (its URDF copied
# away from the SRDF beside it, whose left arm ends at the forearm), side by side
cp tests/data/urdf/setup/biped.urdf "$scratch/biped.urdf"
"$cli" retarget resources/projects/kid_wave.marionette --robot "$scratch/biped.urdf" -o "$scratch/wave-biped.marionette" >/dev/null 2>&1
"$cli" render resources/projects/kid_wave.marionette --clip wave --frames 66:66 --size 480x540 --camera front -o "$scratch/wave-kid.png" >/dev/null
"$cli" render "$scratch/wave-biped.marionette" --clip wave --frames 66:66 --size 480x540 --camera front -o "$scratch/wave-biped.png" >/dev/null
convert "$scratch/wave-kid.png" "$scratch/wave-biped.png" +append -strip -define png:exclude-chunks=date,time "$out_dir/retarget-wave.png"

# the editor on its bundled sample project
"$editor" --screenshot "$out_dir/editor.png" --size 1280x800 resources/projects/kid_wave.marionette >/dev/null
# the Robot setup dialog on the bundled humanoid fresh from its URDF
"$editor" --screenshot "$out_dir/robot-setup.png" --robot-setup robots/kid/kid.urdf >/dev/null

# a new animator's first steps in the real window (Xvfb, software GL): scripts/walkthrough.sh
MARIONETTE_BUILD_DIR="$build_dir" bash "$source_dir/scripts/walkthrough.sh" "$scratch/walk" >/dev/null
cp "$scratch/walk/02-drag.png" "$out_dir/walk-drag.png"
cp "$scratch/walk/03-key.png" "$out_dir/walk-key.png"
cp "$scratch/walk/05-check.png" "$out_dir/walk-check.png"
cp "$scratch/walk/06-export-dialog.png" "$out_dir/walk-export.png"

for picture in kid-iso kid-front kid-pose arm7 rhomboid kid-kick retarget-wave editor robot-setup walk-drag walk-key walk-check walk-export; do
  file="$out_dir/$picture.png"
  [ -s "$file" ] || { echo "make-doc-pictures: $file was not written" >&2; exit 1; }
  echo "$file $(stat -c %s "$file")"
done
