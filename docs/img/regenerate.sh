#!/usr/bin/env bash
# Regenerates the README's figures from the tool itself.
set -euo pipefail
cd "$(dirname "$0")/../.."
cargo run --release -q -- run --quiet --out out/readme-run >/dev/null
cargo run --release -q -- study rod-position --quiet --fresh --out out/readme-rod-position >/dev/null
cp out/readme-run/trajectory.png docs/img/trajectory.png
cp out/readme-run/velocities.png docs/img/velocities.png
cp out/readme-rod-position/contour-w_d.png docs/img/rod-position-w_d.png
cp out/readme-rod-position/contour-gamma_deg.png docs/img/rod-position-gamma.png
cargo run --release -q -- continue --homotopy thesis-inertia --out out/readme-homotopy >/dev/null
cp out/readme-homotopy/branch.png docs/img/homotopy-branch.png
cargo run --release -q -- frontier --quiet --sweep out/readme-rod-position --out out/readme-frontier >/dev/null
cargo run --release -q -- regime out/readme-rod-position --quiet >/dev/null
cp out/readme-rod-position/regime.png docs/img/rod-position-regime.png
cargo run --release -q -- validate --quiet --out out/readme-validate >/dev/null
cp out/readme-validate/validation.png docs/img/validation.png
cp out/readme-validate/dataset-rabault2019.png docs/img/rabault2019-validate.png
cargo run --release -q -- disperse --n 200 --set units.chord_m=0.03 --set release.height_m=15 --set wind.model=log --set wind.u_star=0.55 --set wind.turbulence=ou --quiet --fresh --out out/readme-disperse >/dev/null
cp out/readme-disperse/kernel.png docs/img/dispersal-kernel.png
cp out/readme-disperse/landings.png docs/img/dispersal-landings.png
cargo run --release -q -- seed --outline examples/seeds/sycamore-a.csv --mass-mg 232 --nut-length-mm 10 --nut-width-mm 7 --nut-thickness-mm 4.5 --nut-mass-mg 140 --vein-diameter-mm 0.8 --vein-share 0.7 --out out/readme-seed >/dev/null
cp out/readme-seed/outline.png docs/img/seed-outline.png
# The viewer's still: the default run at t = 30, paused (needs Chromium).
chromium --headless --no-sandbox --disable-gpu --disable-quic --no-first-run \
  --disable-background-networking --disable-component-update --disable-sync --hide-scrollbars \
  --user-data-dir="$(mktemp -d)" --window-size=1000,620 --virtual-time-budget=500 \
  --screenshot=docs/img/viewer.png "file://$PWD/out/readme-run/flight.html#t=30&paused" 2>/dev/null
echo "docs/img updated"
