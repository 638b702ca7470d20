#!/usr/bin/env bash
# Physics and environment throughput on the GPU: Allegro, long synthetic clip, 8192 and 16384 worlds.
set -uo pipefail
cd "$(dirname "$0")/../.."
out=${OUT:-outputs/bench}; mkdir -p "$out"
nvidia-smi --query-gpu=name,memory.total --format=csv,noheader | tee "$out/gpu.txt"
common="hand=allegro clip=lidbox-0-300 sim=warp paths.cache=outputs/devcache"
for n in ${SIZES:-8192 16384}; do
  PYTHONUNBUFFERED=1 python -m src.sim.bench $common num_envs=$n steps=${STEPS:-100} 2>&1 | tee "$out/bench-$n.txt"
done
