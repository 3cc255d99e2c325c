#!/usr/bin/env bash
# Regenerates README's pictures: the PUMA 560 drawn with its DH frames (SVG, and a PNG of it).
# Needs rsvg-convert (Debian's librsvg2-bin). tests/draw.rs checks that docs/puma560.svg is
# what `dhomega draw` prints today, so a change to the figures shows up as a failing test.
set -euo pipefail
cd "$(dirname "$0")/.."
cargo run --quiet --release -- draw puma560 --q "0,pi/2,-pi/2,0,0,0" -o docs/puma560.svg
rsvg-convert docs/puma560.svg -o docs/puma560.png
echo "docs/puma560.svg and docs/puma560.png regenerated"
