#!/usr/bin/env bash
# Concurrent training runs on one GPU for <minutes> each: train.sh <minutes> <method>:<clip>[:<hand>[:<overrides>]] ...
# <overrides>: Hydra overrides for that run only, space-separated in one quoted spec, e.g.
# "ours:lidbox-0-100:allegro:env.terminations.early_task=0.5"; the run gets a run.tag made from them
# (here -early_task_0.5), so variants of one method run side by side; "ours:lidbox-0-100:allegro:seed=1" is
# seed 1 of ours, untagged; so is "...:seed=1 rl.max_minutes=17" (that run's own cap, e.g. for one resumed
# from an earlier call beside new ones). `run.variant=` keeps these names: without it the overrides would
# also name the directory (src/rundir.py), the budget and sim=warp included.
# Each run logs to its run directory; the CSV logs, one combined stdout log and eval summaries go to $OUT.
set -uo pipefail
cd "$(dirname "$0")/../.."
source ops/device/tags.sh
minutes=$1; shift
out=${OUT:-outputs/device}; mkdir -p "$out"
nvidia-smi --query-gpu=name --format=csv,noheader | tee "$out/gpu.txt"
# each (hand, clip)'s stage artifacts once, before the runs (solve.sh and compare.sh do this inside their
# timed budget and set ARTIFACTS_READY)
pairs=(); for spec in "$@"; do IFS=: read -r _ clip hand _ <<< "$spec"; pairs+=("${hand:-allegro}:$clip"); done
if [[ -z ${ARTIFACTS_READY:-} ]]; then
  bash ops/device/kernels.sh | tee -a "$out/train.log" || exit 1
  bash ops/device/artifacts.sh "${pairs[@]}" | tee -a "$out/train.log" || exit 1
fi
stamp=$(mktemp); trap 'rm -f "$stamp"' EXIT  # this call's runs are those written after it
pids=()
for spec in "$@"; do
  IFS=: read -r method clip hand extra <<< "$spec"
  hand=${hand:-allegro}
  runtag=$(run_tag "${extra:-}"); tag=$(log_tag "$method" "$clip" "$hand" "${extra:-}")
  # one combined log with a [tag] on each line: the device brings back at most 8 files
  ( PYTHONUNBUFFERED=1 python -m src.rl.train hand=$hand clip=$clip method=$method sim=warp \
      paths.cache=outputs/devcache rl.max_minutes=$minutes ${EXTRA:-} ${extra:-} "run.tag=$runtag" run.variant= 2>&1 | sed -u "s/^/[$tag] /" >> "$out/train.log" ) &
  pids+=($!)
done
# pack the CSV logs into $OUT every 20 s (one file, however many runs), so a call cut short still
# brings its curves back
mine() { find outputs/runs -path "*/seed*" -name "$1" -newer "$stamp" 2>/dev/null; }  # this call's runs' files
logs() { mine log.csv | tar czf "$out/logs.tmp" -T - 2>/dev/null && mv "$out/logs.tmp" "$out/logs.tar.gz"; }
( while true; do sleep 20; logs; done ) & copier=$!
for p in "${pids[@]}"; do wait "$p"; done
kill $copier 2>/dev/null
logs
# one archive (the device returns at most 8 files): configs and eval artifacts; no checkpoints
mine config.yaml | xargs -r -n1 dirname | tar czf "$out/runs.tar.gz" --exclude='*.pt' --exclude=policy.npz -T -
# KEEP_CHECKPOINTS=1: each run of this call whole (checkpoints, log, config; one archive per run, since a
# file coming back holds at most 16 MiB), so a later session can resume it on a fresh machine: unpack the
# archives in the project's root (`tar xzf ckpt-N.tar.gz`) and carry outputs/runs/... in the call that
# trains it again. Only a call that ends by itself packs them: one cut off at its limit brings none back.
if [[ -n ${KEEP_CHECKPOINTS:-} ]]; then
  i=0
  for d in $(mine last.pt | xargs -r -n1 dirname | sort -u); do
    # last.pt without the episodes in flight (about 18 kB a world): the resumed run starts fresh episodes
    # with the learner, curriculum and counters it had
    python -c "import sys; from pathlib import Path; from src.rl import checkpoint as c; d = Path(sys.argv[1]); \
s = c.load(d / 'last.pt'); [s.pop(k, None) for k in ('env', 'obs')]; c.save(d / 'portable.pt', s)" "$d" || continue
    i=$((i + 1))
    # --exclude matches the names on disk, --transform renames in the archive: portable.pt is stored as last.pt
    tar czf "$out/ckpt-$i.tar.gz" --transform 's#/portable\.pt$#/last.pt#' --exclude=policy.npz --exclude=last.pt "$d"
    rm -f "$d/portable.pt"
  done
fi
for f in $(mine '*-eval.csv'); do echo "$f: $(tail -n +2 "$f" | cut -d, -f2 | paste -sd' ')"; done
grep -h "add_auc=" "$out/train.log"
