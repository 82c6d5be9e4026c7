#!/usr/bin/env bash
# A new animator's walk through the editor in a real X window (Xvfb, software GL), driven with
# xdotool: open the sample, drag the right hand, key it, play, check, export, save, reopen. A
# screenshot of the window after each step goes to OUT_DIR (NN-step.png), to look at; the user
# guide's walk-*.png pictures are four of them (scripts/make-doc-pictures.sh).
#
#   bash scripts/walkthrough.sh OUT_DIR
#
# Needs xvfb-run, xdotool and ImageMagick's import; the editor comes from
# ${MARIONETTE_BUILD_DIR:-build}/app. The window opens at its default size (fresh settings).
set -euo pipefail
[ $# -eq 1 ] || { echo "usage: walkthrough.sh OUT_DIR" >&2; exit 2; }
source_dir=$(cd "$(dirname "$0")/.." && pwd)
build_dir=$(cd "$source_dir" && realpath "${MARIONETTE_BUILD_DIR:-build}")
editor="$build_dir/app/marionette"
[ -x "$editor" ] || { echo "walkthrough: $editor is missing; build first (bash scripts/build.sh)" >&2; exit 1; }
for program in xvfb-run xdotool import; do
  command -v "$program" > /dev/null || { echo "walkthrough: $program is missing" >&2; exit 1; }
done
mkdir -p "$1"
out_dir=$(realpath "$1")

# the walk itself runs inside the X server
if [ -z "${WALKTHROUGH_INSIDE:-}" ]; then
  exec env WALKTHROUGH_INSIDE=1 xvfb-run -a -s "-screen 0 1600x1000x24" bash "$0" "$out_dir"
fi

scratch=$(mktemp -d)
editor_pid=
cleanup() { [ -n "$editor_pid" ] && kill "$editor_pid" 2> /dev/null; rm -rf "$scratch"; }
trap cleanup EXIT
export QT_QPA_PLATFORM=xcb HOME="$scratch" XDG_CONFIG_HOME="$scratch/config" XDG_DATA_HOME="$scratch/data"
export XDG_CACHE_HOME="$scratch/cache" XDG_RUNTIME_DIR="$scratch/runtime"
mkdir -p "$XDG_RUNTIME_DIR" "$HOME/Documents" && chmod 700 "$XDG_RUNTIME_DIR"
step=0
shot() { # NAME [SECONDS]: the editor's window after a step, once SECONDS (default 1) have passed
  step=$((step + 1))
  sleep "${2:-1}"
  # the editor's window (and its dialogs, which open over it), cut out of the screen
  import -window root -crop "${WIDTH}x${HEIGHT}+${X}+${Y}" +repage "$out_dir/$(printf '%02d' $step)-$1.png"
  echo "walkthrough: $(printf '%02d' $step)-$1.png"
}
start() { # FILE: the editor on FILE, until its window is there
  "$editor" "$1" > "$scratch/editor.log" 2>&1 &
  editor_pid=$!
  window=$(timeout 60 xdotool search --sync --onlyvisible --name "Marionette" | head -n 1)
  [ -n "$window" ] || { echo "walkthrough: the editor showed no window within 60 s:" >&2; cat "$scratch/editor.log" >&2; exit 1; }
  xdotool windowactivate --sync "$window" 2> /dev/null || xdotool windowfocus --sync "$window"
  sleep 8 # meshes (read in the background: a press before they are in orbits the view) and the first check
}
keys() { xdotool key --clearmodifiers "$@"; } # to the focused window, as a keyboard does
# without a window manager a closed dialog hands the focus back to no one: give it to the editor
focus_editor() { xdotool windowfocus --sync "$window" 2> /dev/null || true; sleep 0.3; }

# 1. open the sample
start "$source_dir/resources/projects/kid_wave.marionette"
eval "$(xdotool getwindowgeometry --shell "$window")" # X, Y, WIDTH, HEIGHT
# the front view (1), so that the hand is where the drag below presses
xdotool mousemove "$((X + 620))" "$((Y + 120))"
keys 1
shot open

# 2. drag the right hand up and out, in a few steps as a hand would (where the front view of the
# default window shows it; the picture tells whether the drag took)
hand_x=$((X + 548)) hand_y=$((Y + 262))
# the lower arm, just above the fist; one xdotool run, a step every 0.15 s as a hand moves
moves=()
for i in 1 2 3 4 5 6 7 8; do
  moves+=(mousemove "$((hand_x + 6 * i))" "$((hand_y - 8 * i))" sleep 0.15)
done
xdotool mousemove "$hand_x" "$hand_y" sleep 0.3 mousedown 1 sleep 0.2 "${moves[@]}" sleep 0.3 mouseup 1
shot drag

# 3. key it at the current time, move on half a second and key again
keys k
keys period period period period period period period period period period period period period period period
keys k
shot key

# 4. play (Space), look mid-play, pause
keys space
sleep 1.5
shot play 0
keys space

# 5. check: the verdict of the background check, and the solver's words on its tab
shot check 3

# 6. export the clip (Ctrl+E, the dialog's own file name in ~/Documents, Export)
keys ctrl+e
shot export-dialog 1
keys Return
shot exported 3
keys Escape
cp "$HOME"/Documents/*.csv "$out_dir/walk.csv" 2> /dev/null || true

# 7. save: the sample is a template, so Save asks where (type the path in the file dialog)
focus_editor
keys ctrl+s
sleep 1.5
shot save-dialog 0
keys ctrl+a
xdotool type --delay 5 "$out_dir/walk.marionette"
keys Return
shot saved 2

# 8. quit and reopen the saved project
focus_editor
keys ctrl+q
sleep 2
kill "$editor_pid" 2> /dev/null || true
wait "$editor_pid" 2> /dev/null || true
editor_pid=
[ -f "$out_dir/walk.marionette" ] || echo "walkthrough: the project was not saved to $out_dir/walk.marionette" >&2
[ -f "$out_dir/walk.csv" ] || echo "walkthrough: the clip was not exported to $out_dir/walk.csv" >&2
start "$out_dir/walk.marionette"
shot reopen
