#!/usr/bin/env bash
# The method x hand comparison on one GPU:
#   compare.sh <minutes> "<hand> ..." ["<clip> ..."] ["<method> ..."]
# <minutes> is each run's wall budget counted from the start of the kernel builds (as solve.sh counts
# it); the runs' own setup and final evaluation come on top. Builds each hand's MuJoCo Warp kernels once
# and every (hand, clip)'s artifacts (timed into $OUT/build.txt), so the side-by-side runs load them
# instead of each making its own, then trains every (hand, clip, method) with train.sh for what is left.
# Then: python -m src.eval.heatmap <folder>.
set -uo pipefail
cd "$(dirname "$0")/../.."
usage="usage: compare.sh <minutes> \"<hand> ...\" [\"<clip> ...\"] [\"<method> ...\"]"
[[ $# -ge 2 && ${1:-} =~ ^[0-9]+([.][0-9]+)?$ && -n ${2// /} ]] || { echo "$usage" >&2; exit 2; }
minutes=$1; hands=$2; clips=${3:-"lidbox-0-100 lidbox-0-300"}
methods=${4:-"ours task_aux objdex maniptrans kinematic"}
out=${OUT:-outputs/device}; mkdir -p "$out"; : > "$out/build.txt"
SECONDS=0
for h in $hands; do  # one after another, so the modules both hands use compile once
  start=$SECONDS
  bash ops/device/build.sh $h ${clips%% *} || exit 1
  echo "kernel build and scene ($h): $((SECONDS - start)) s" | tee -a "$out/build.txt"
done
pairs=(); for h in $hands; do for c in $clips; do pairs+=("$h:$c"); done; done
bash ops/device/artifacts.sh "${pairs[@]}" | tee -a "$out/build.txt" || exit 1
export ARTIFACTS_READY=1
train_min=$(python -c "print(round(max(0.5, $minutes - $SECONDS / 60), 2))") || exit 1
echo "training budget per run: $train_min min" | tee -a "$out/build.txt"
specs=()
for h in $hands; do for c in $clips; do for m in $methods; do specs+=("$m:$c:$h"); done; done; done
bash ops/device/train.sh "$train_min" "${specs[@]}"
