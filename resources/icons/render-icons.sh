#!/usr/bin/env bash
# Renders the PNG sizes of the application icon from marionette.svg (needs rsvg-convert from
# Debian's librsvg2-bin). The PNGs are committed; run this after editing the SVG.
set -euo pipefail
cd "$(dirname "$0")"
for size in 16 32 48 64 128 256; do
  rsvg-convert -w "$size" -h "$size" marionette.svg -o "marionette-$size.png"
done
