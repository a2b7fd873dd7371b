#!/usr/bin/env bash
# The main job (README, command 1): set-up, a Release build of the CLI and the demo, then the demo:
# synthetic 3D video of people -> SHvr / aMRG / MDS / SRG descriptors -> frame-to-frame similarity
# matrices (PNG, .npy), temporal filtering, ROC against the ground truth, best transition.
# Output goes to ${DESCRY_DEMO_OUT:-out/demo}.
set -euo pipefail
cd "$(dirname "$0")/.."
jobs="${DESCRY_JOBS:-2}"

scripts/setup.sh
cmake -S . -B build/release -DCMAKE_BUILD_TYPE=Release -DDESCRY_WERROR=ON -DDESCRY_UNOPTIMISED_EXTRAS=OFF >/dev/null
cmake --build build/release -j "$jobs" --target descry_cli example_demo
build/release/bin/example_demo "${DESCRY_DEMO_OUT:-out/demo}"
