#!/usr/bin/env bash
# Each (hand, clip)'s stage artifacts (demo, retarget, contacts) into outputs/devcache, one pair after another:
#   artifacts.sh <hand>:<clip> ...   (extra Hydra overrides for all of them in $EXTRA)
# Artifacts that are current are only checked. A stale cache would otherwise be rebuilt by every run of a
# pair at once (retargeting the long clip took 41 s per run on an H100). Prints each pair's seconds.
set -uo pipefail
cd "$(dirname "$0")/../.."
for pair in $(printf '%s\n' "$@" | sort -u); do
  start=$SECONDS
  # shellcheck disable=SC2086
  log=$(python -m src.contact hand=${pair%%:*} clip=${pair#*:} paths.cache=outputs/devcache ${EXTRA:-} 2>&1)
  rc=$?
  [[ $rc -eq 0 ]] || { echo "$log" | tail -20 >&2; echo "artifacts.sh: $pair failed (rc $rc)" >&2; exit 1; }
  echo "[artifacts] $pair: $(echo "$log" | tail -n 1) ($((SECONDS - start)) s)"
done
