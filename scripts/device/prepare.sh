#!/usr/bin/env bash
# Build (on the CPU) every stage artifact the GPU runs read, into outputs/devcache.
set -euo pipefail
cd "$(dirname "$0")/../.."
hands=${HANDS:-"allegro schunk inspire"}
clips=${CLIPS:-"lidbox-0-100 lidbox-0-300"}
for h in $hands; do
  for c in $clips; do
    python -m src.contact hand=$h clip=$c paths.cache=outputs/devcache sim=cpu | tail -n 1
  done
done
du -sh outputs/devcache
