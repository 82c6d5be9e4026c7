#!/usr/bin/env bash
# Runs scripts/make-doc-pictures.sh into a scratch folder and checks that it makes every picture
# the README and the guides show and every picture committed in docs/images, each a complete PNG
# of a sensible size, so the script cannot rot unnoticed. Usage: check-doc-pictures.sh BUILD_DIR
set -euo pipefail
source_dir=$(cd "$(dirname "$0")/.." && pwd)
build_dir=$(realpath "${1:?usage: check-doc-pictures.sh BUILD_DIR}")
scratch=$(mktemp -d)
trap 'rm -rf "$scratch"' EXIT
fail() { echo "doc-pictures: $*" >&2; exit 1; }

MARIONETTE_BUILD_DIR="$build_dir" bash "$source_dir/scripts/make-doc-pictures.sh" "$scratch/images"

# what the docs show and what is committed
mapfile -t shown < <(grep -ho 'images/[A-Za-z0-9_.-]*\.png' "$source_dir/README.md" "$source_dir"/docs/*.md | sed 's|^images/||' | sort -u)
[ ${#shown[@]} -gt 0 ] || fail "the README and the guides show no pictures"
mapfile -t committed < <(cd "$source_dir/docs/images" 2>/dev/null && ls -- *.png 2>/dev/null | sort -u)
for picture in "${committed[@]}"; do
  [ -f "$scratch/images/$picture" ] || fail "docs/images/$picture is committed but the script no longer makes it"
done
for picture in "${shown[@]}"; do
  file="$scratch/images/$picture"
  [ -f "$file" ] || fail "$picture is shown by the docs but the script does not make it"
  [ -f "$source_dir/docs/images/$picture" ] || fail "$picture is shown by the docs but docs/images/$picture is not there"
  # signature, header chunk first, end chunk last: a complete PNG
  [ "$(head -c 16 "$file" | od -An -tx1 | tr -d ' \n')" = 89504e470d0a1a0a0000000d49484452 ] || fail "$picture is not a PNG"
  [ "$(tail -c 8 "$file" | od -An -tx1 | tr -d ' \n')" = 49454e44ae426082 ] || fail "$picture is a truncated PNG"
  read -r width height < <(od -An -tu1 -j16 -N8 "$file" | awk '{print $1*16777216+$2*65536+$3*256+$4, $5*16777216+$6*65536+$7*256+$8}')
  size=$(stat -c %s "$file")
  echo "doc-pictures: $picture ${width}x${height}, $size bytes"
  [ "$width" -ge 320 ] && [ "$height" -ge 200 ] || fail "$picture is only ${width}x${height} pixels"
  [ "$size" -ge 8000 ] || fail "$picture is only $size bytes: an empty picture?"
  [ "$size" -le 500000 ] || fail "$picture is $size bytes: keep the pictures under 500 kB"
done
echo "doc-pictures: the script makes all ${#shown[@]} pictures the docs show"
