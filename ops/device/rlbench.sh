#!/usr/bin/env bash
# Training throughput on one GPU (python -m src.rl.bench, the reference's epoch: 4096 worlds x 32 steps, 4
# minibatches, 5 mini-epochs): the rollout captured as a CUDA graph and eager, the code before this work
# (a copy of it in outputs/mainsrc, carried; its log's epoch times), the buffers sized from measured use
# (`sized`: NCONMAX, NJMAX) and k runs sharing the card (`share<k>`).
# Summary lines -> $OUT/rlbench.txt, every log -> $OUT/rlbench-logs.tar.gz.
set -uo pipefail
cd "$(dirname "$0")/../.."
out=${OUT:-outputs/device}; mkdir -p "$out" /tmp/rlb; res=$out/rlbench.txt
nvidia-smi --query-gpu=name --format=csv,noheader | tee -a "$res"
bash ops/device/kernels.sh | tee -a "$res"
common=${COMMON:-"hand=allegro clip=lidbox-0-100 method=ours sim=warp paths.cache=$PWD/outputs/devcache"}
bench() {  # bench <tag> <overrides...>
  local tag=$1; shift
  timeout "${LIMIT:-240}" python -m src.rl.bench $common "$@" > "/tmp/rlb/$tag.log" 2>&1
  echo "[$tag] rc=$? $(tail -n1 "/tmp/rlb/$tag.log")" | tee -a "$res"
}
pack() { tar czf "$out/rlbench-logs.tar.gz" -C /tmp rlb 2>/dev/null; }
for step in ${STEPS:-captured eager main share}; do
  case $step in
    captured) bench captured rl.capture=on bench.epochs=${EPOCHS:-50} ;;
    sized)  # the contact and constraint buffers sized from measured use
      bench sized rl.capture=on bench.epochs=${EPOCHS:-50} sim.warp.nconmax=${NCONMAX:-16} sim.warp.njmax=${NJMAX:-256} ;;
    eager) bench eager rl.capture=off bench.epochs=${EAGER_EPOCHS:-20} ;;
    main)  # the former code at the same settings: its own training loop, timed by its log
      if [[ -d outputs/mainsrc ]]; then
        ( cd outputs/mainsrc && timeout "${LIMIT:-240}" python -m src.rl.train $common rl.horizon=32 \
            rl.ppo.minibatches=4 rl.max_minutes=${MAIN_MINUTES:-0.8} paths.outputs=/tmp/rlb/main > /tmp/rlb/main.log 2>&1 )
        log=$(find /tmp/rlb/main -name log.csv | head -1)
        python - "$log" <<'PY' | tee -a "$res"
import csv, sys
rows = list(csv.DictReader(open(sys.argv[1])))
n = int(rows[1]["env_steps"]) - int(rows[0]["env_steps"])  # samples an epoch
rows = rows[5:] if len(rows) > 10 else rows[1:]  # past the first epochs' warm-up
t = [float(r["time_iteration_s"]) for r in rows]
print(f"[main] epochs={len(t)} epoch_ms={1e3 * sum(t) / len(t):.0f} samples_per_s={n * len(t) / sum(t):.0f}"
      f" collect_ms={1e3 * sum(float(r['time_collect_s']) for r in rows) / len(t):.0f}"
      f" update_ms={1e3 * sum(float(r['time_update_s']) for r in rows) / len(t):.0f}")
PY
      fi ;;
    share*)  # share<k> (default 4): k runs at once on this card
      k=${step#share}; k=${k:-4}; pids=()
      for i in $(seq 1 "$k"); do
        ( timeout "${LIMIT:-240}" python -m src.rl.bench $common rl.capture=on bench.epochs=${SHARE_EPOCHS:-20} \
            seed=$i > "/tmp/rlb/share$k-$i.log" 2>&1; echo "[share$i/$k] rc=$? $(tail -n1 /tmp/rlb/share$k-$i.log)" >> "$res" ) &
        pids+=($!)
      done
      for p in "${pids[@]}"; do wait "$p"; done
      grep "^\[share./$k\]" "$res" | tail -n "$k" ;;
  esac
  pack
done
