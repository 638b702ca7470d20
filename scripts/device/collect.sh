#!/usr/bin/env bash
# Bring a device call's runs into a results folder: collect.sh <folder the call's files came to> <results/name>
# Keeps each run's config.yaml, log.csv and eval summaries (no checkpoints, no exported policy), one
# folder per run named <method>-<hand>-<clip>-<seed dir>, plus the call's text files (gpu, build, solve).
set -euo pipefail
shopt -s nullglob
[[ $# -eq 2 ]] || { echo "usage: collect.sh <folder with runs.tar.gz> <results/name>" >&2; exit 2; }
src=$1; dest=$2
[[ -f $src/runs.tar.gz ]] || { echo "collect.sh: $src/runs.tar.gz not found (did the call finish?)" >&2; exit 2; }
tmp=$(mktemp -d); trap 'rm -rf "$tmp"' EXIT
tar xzf "$src/runs.tar.gz" -C "$tmp"
runs=("$tmp"/outputs/runs/*/*/*/*/seed*)
[[ ${#runs[@]} -gt 0 ]] || { echo "collect.sh: no runs in $src/runs.tar.gz" >&2; exit 1; }
mkdir -p "$dest"
for run in "${runs[@]}"; do
  IFS=/ read -r hand clip method seed <<< "${run#"$tmp"/outputs/runs/*/}"
  to="$dest/$method-$hand-$clip-$seed"
  mkdir -p "$to/eval"
  cp "$run/config.yaml" "$to/"
  [[ -f $run/log.csv ]] && cp "$run/log.csv" "$to/"  # kinematic replays train nothing, so log nothing
  for f in "$run"/eval/*-eval.csv "$run"/eval/*-eval.npz; do cp "$f" "$to/eval/"; done
done
for f in "$src"/*.txt; do cp "$f" "$dest/"; done
echo "collected ${#runs[@]} runs into $dest"
