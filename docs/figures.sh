#!/usr/bin/env bash
# Regenerates README's pictures: the PUMA 560 drawn with its DH frames (SVG, and a PNG of it),
# and a screenshot of its teaching page. Needs rsvg-convert (Debian's librsvg2-bin) and
# chromium. tests/draw.rs checks that docs/puma560.svg is
# what `dhomega draw` prints today, so a change to the figures shows up as a failing test.
set -euo pipefail
cd "$(dirname "$0")/.."
cargo run --quiet --release -- draw puma560 --q "0,pi/2,-pi/2,0,0,0" -o docs/puma560.svg
rsvg-convert docs/puma560.svg -o docs/puma560.png
page="$(mktemp -d)"
cargo run --quiet --release -- page puma560 -o "$page/puma560.html"
chromium --headless --no-sandbox --disable-gpu --disable-quic --no-first-run \
    --disable-background-networking --disable-component-update --disable-sync \
    --hide-scrollbars --user-data-dir="$page/profile" --window-size=1100,1250 \
    --screenshot="$PWD/docs/puma560-page.png" \
    "file://$page/puma560.html?q=0,1.2,-2.4,0.5,0.9,0&qd=1,0.5,-0.5,0,1,0" 2>/dev/null
rm -rf "$page"
echo "docs/puma560.svg, docs/puma560.png and docs/puma560-page.png regenerated"
