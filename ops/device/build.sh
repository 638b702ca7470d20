#!/usr/bin/env bash
# Build one hand's MuJoCo Warp kernels (and its scene) into the warp cache: build.sh <hand> <clip> [log].
# A tiny benchmark does it; its log goes to [log] (default /tmp/build-<hand>.log), its tail is printed if it fails.
set -uo pipefail
cd "$(dirname "$0")/../.."
log=${3:-/tmp/build-$1.log}
bash ops/device/kernels.sh || exit 1  # the kernels prebuilt on the CPU, if carried
python -m src.sim.bench hand=$1 clip=$2 sim=warp num_envs=64 steps=5 bench.warmup=1 \
  paths.cache=outputs/devcache > "$log" 2>&1 || { tail -20 "$log"; exit 1; }
