#!/usr/bin/env bash
# Bring a device call's runs into a results folder: collect.sh <folder the call's files came to> <results/name>
# Keeps each run's config.yaml, log.csv and eval summaries (no checkpoints, no exported policy), one
# folder per run named <method>-<hand>-<clip>-<seed dir>, plus the call's text files (gpu, build, solve).
set -euo pipefail
src=$1; dest=$2
[[ -f $src/runs.tar.gz ]] || { echo "collect.sh: $src/runs.tar.gz not found (did the call finish?)" >&2; exit 2; }
tmp=$(mktemp -d); trap 'rm -rf "$tmp"' EXIT
tar xzf "$src/runs.tar.gz" -C "$tmp"
mkdir -p "$dest"
for run in "$tmp"/outputs/runs/*/*/*/*/seed*; do
  IFS=/ read -r hand clip method seed <<< "${run#"$tmp"/outputs/runs/*/}"
  to="$dest/$method-$hand-$clip-$seed"
  mkdir -p "$to/eval"
  cp "$run/config.yaml" "$to/"
  [[ -f $run/log.csv ]] && cp "$run/log.csv" "$to/"  # kinematic replays train nothing, so log nothing
  cp "$run"/eval/*-eval.csv "$run"/eval/*-eval.npz "$to/eval/" 2>/dev/null || true
done
cp "$src"/*.txt "$dest/" 2>/dev/null || true
echo "collected $(ls -d "$dest"/*/ | grep -vc figures) runs into $dest"
