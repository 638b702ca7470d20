#!/usr/bin/env bash
# Time to solve (one GPU): solve.sh "<clip> [<clip> ...]" [minutes=8] [methods=ours task_aux objdex] [hand=allegro]
# <minutes> is the wall-clock budget of each run counted from the start of the kernel build, as the bar
# ("ADD-AUC >= 0.8 within 8 minutes, kernel compilation included") counts it.
# A method may carry overrides for its runs, joined by @: "ours ours@env.terminations.early_task=0.5".
# First builds the MuJoCo Warp kernels once (timed: a fresh machine pays this before any run), then
# trains every (method, clip) side by side for what is left of <minutes> (each run's own setup not counted) with
# frequent evaluation, and writes the time-to-solve table (ADD-AUC at 2, 4, 8 minutes of wall time, the
# kernel build included; minutes to 0.8) to $OUT.
set -uo pipefail
cd "$(dirname "$0")/../.."
clips=$1; minutes=${2:-8}; methods=${3:-"ours task_aux objdex"}; hand=${4:-allegro}
out=${OUT:-outputs/device}; mkdir -p "$out"
SECONDS=0
bash ops/device/build.sh $hand ${clips%% *} /tmp/compile.log || exit 1
compile_s=$SECONDS
echo "kernel build and scene ($hand, ${clips%% *}, first build on this machine): ${compile_s} s" | tee "$out/solve.txt"
specs=()
for c in $clips; do for m in $methods; do
  overrides=""; [[ $m == *@* ]] && overrides=${m#*@}
  specs+=("${m%%@*}:$c:$hand:${overrides//@/ }")
done; done
pairs=(); for c in $clips; do pairs+=("$hand:$c"); done
bash ops/device/artifacts.sh "${pairs[@]}" | tee -a "$out/solve.txt" || exit 1
export ARTIFACTS_READY=1
compile_s=$SECONDS  # the startup the curves count: kernel build and artifacts
train_min=$(python -c "print(round(max(0.5, $minutes - $compile_s / 60), 2))")
echo "training budget per run: $train_min min" | tee -a "$out/solve.txt"
EXTRA="${EXTRA:-rl.eval_every=10}" bash ops/device/train.sh "$train_min" "${specs[@]}"
# the table (the curves figure is redrawn here from the logs in logs.tar.gz)
python -m src.eval.curves outputs/runs eval.startup_s=$compile_s | tee -a "$out/solve.txt"
