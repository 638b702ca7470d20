#!/usr/bin/env bash
# Bring runs into a results folder: collect.sh <folder a device call's files came to | run directory> <results/name>
# A device call's runs.tar.gz is unpacked and its runs handed to `python -m src.eval.collect` (per run:
# config.yaml, the log gzipped and thinned, the eval summaries; no checkpoints, one folder per run named
# <method>-<hand>-<clip>-seed<N><tag>), with the call's text notes (gpu, build, solve) copied beside them.
# A run directory (a CPU run's, say) goes to src.eval.collect as it is.
set -euo pipefail
shopt -s nullglob
[[ $# -eq 2 ]] || { echo "usage: collect.sh <folder with runs.tar.gz | run directory> <results/name>" >&2; exit 2; }
src=$1; dest=$2
tmp=$(mktemp -d); trap 'rm -rf "$tmp"' EXIT
notes=()
if [[ -f $src/config.yaml ]]; then
  runs=$src
else
  [[ -f $src/runs.tar.gz ]] || { echo "collect.sh: neither $src/runs.tar.gz (did the call finish?) nor $src/config.yaml (a run directory) found" >&2; exit 2; }
  tar xzf "$src/runs.tar.gz" -C "$tmp"
  [[ -d $tmp/outputs/runs ]] || { echo "collect.sh: no runs in $src/runs.tar.gz" >&2; exit 1; }
  runs=$tmp/outputs/runs
  notes=("$src"/*.txt)  # the call's gpu, build and solve notes
fi
python -m src.eval.collect "$runs" "eval.collect_to=$dest" > /dev/null
for f in "${notes[@]}"; do cp "$f" "$dest/"; done
echo "collected $runs into $dest"
