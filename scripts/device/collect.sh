#!/usr/bin/env bash
# Bring runs into a results folder: collect.sh <folder a device call's files came to | run directory> <results/name>
# Keeps each run's config.yaml, log.csv (as log.csv.gz) and eval summaries (no checkpoints, no exported
# policy), one folder per run named <method>-<hand>-<clip>-<seed dir>, plus a device call's text files
# (gpu, build, solve). A run directory (outputs/runs/<sweep>/<hand>/<clip>/<method>/seed<N>, e.g. a CPU
# run) is collected alone.
set -euo pipefail
shopt -s nullglob
[[ $# -eq 2 ]] || { echo "usage: collect.sh <folder with runs.tar.gz | run directory> <results/name>" >&2; exit 2; }
src=$1; dest=$2
tmp=$(mktemp -d); trap 'rm -rf "$tmp"' EXIT
if [[ -f $src/config.yaml ]]; then
  src=$(cd -- "$src" && pwd -P)  # whole, so that its last four names are the run's
  [[ ${src##*/} == seed* ]] || { echo "collect.sh: $src is not a run directory (outputs/runs/<sweep>/<hand>/<clip>/<method>/seed<N>)" >&2; exit 2; }
  runs=("$src") notes=()
else
  [[ -f $src/runs.tar.gz ]] || { echo "collect.sh: neither $src/runs.tar.gz (did the call finish?) nor $src/config.yaml (a run directory) found" >&2; exit 2; }
  tar xzf "$src/runs.tar.gz" -C "$tmp"
  runs=("$tmp"/outputs/runs/*/*/*/*/seed*)
  [[ ${#runs[@]} -gt 0 ]] || { echo "collect.sh: no runs in $src/runs.tar.gz" >&2; exit 1; }
  notes=("$src"/*.txt)  # the call's gpu, build and solve notes
fi
mkdir -p "$dest"
for run in "${runs[@]}"; do
  IFS=/ read -ra names <<< "$run"
  hand=${names[-4]} clip=${names[-3]} method=${names[-2]} seed=${names[-1]}
  to="$dest/$method-$hand-$clip-$seed"
  mkdir -p "$to/eval"
  cp "$run/config.yaml" "$to/"
  # gzipped: the committed logs made 20 of the results' 24 MiB, which every device call carries (-n: no
  # name or time in the header, so the same log gives the same bytes). Kinematic replays log nothing.
  if [[ -f $run/log.csv ]]; then gzip -9nc "$run/log.csv" > "$to/log.csv.gz"; fi
  for f in "$run"/eval/*-eval.csv "$run"/eval/*-eval.npz; do cp "$f" "$to/eval/"; done
done
for f in "${notes[@]}"; do cp "$f" "$dest/"; done
echo "collected ${#runs[@]} runs into $dest"
