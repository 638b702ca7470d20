#!/usr/bin/env bash
# The method x hand comparison on one GPU:
#   compare.sh <minutes> "<hand> ..." ["<clip> ..."] ["<method> ..."]
# <minutes> is each run's wall budget counted from the start of the kernel builds (as solve.sh counts
# it); the runs' own setup and final evaluation come on top. Builds each hand's MuJoCo Warp kernels once,
# the hands side by side (timed into $OUT/build.txt), so the side-by-side runs load them instead of each
# compiling its own, then trains every (hand, clip, method) with train.sh for what is left. Then: python -m src.eval.heatmap <folder>.
set -uo pipefail
cd "$(dirname "$0")/../.."
usage="usage: compare.sh <minutes> \"<hand> ...\" [\"<clip> ...\"] [\"<method> ...\"]"
[[ $# -ge 2 && ${1:-} =~ ^[0-9]+([.][0-9]+)?$ && -n ${2// /} ]] || { echo "$usage" >&2; exit 2; }
minutes=$1; hands=$2; clips=${3:-"lidbox-0-100 lidbox-0-300"}
methods=${4:-"ours task_aux objdex maniptrans kinematic"}
out=${OUT:-outputs/device}; mkdir -p "$out"; : > "$out/build.txt"
SECONDS=0
# the hands build side by side: each build is bound by a few long modules, not by the cores
pids=()
for h in $hands; do
  ( bash scripts/device/build.sh $h ${clips%% *} && echo "kernel build and scene ($h): $SECONDS s" | tee -a "$out/build.txt" ) &
  pids+=($!)
done
for p in "${pids[@]}"; do wait "$p" || exit 1; done
echo "all builds: $SECONDS s" | tee -a "$out/build.txt"
train_min=$(python -c "print(round(max(0.5, $minutes - $SECONDS / 60), 2))") || exit 1
echo "training budget per run: $train_min min" | tee -a "$out/build.txt"
specs=()
for h in $hands; do for c in $clips; do for m in $methods; do specs+=("$m:$c:$h"); done; done; done
bash scripts/device/train.sh "$train_min" "${specs[@]}"
