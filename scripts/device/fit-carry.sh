#!/usr/bin/env bash
# Checks that the last wheel-staging call fits the 64 MiB a device call carries, and halves its part when
# it does not: that call carries the working tree (results included, which grow), outputs/devcache,
# outputs/devkernels.tar.gz and the last part of .devwhl beside install.sh. Halving moves the second half
# and install.sh into a new last folder, so one more staging call copies the first half like the others.
# Prints the staging calls to make. prepare.sh runs it last. CARRY_LIMIT_MIB overrides the limit (tests).
set -euo pipefail
cd "$(dirname "$0")/../.."
mib=${CARRY_LIMIT_MIB:-64}
limit=$((mib * 1024 * 1024))
shopt -s nullglob
parts=(.devwhl/p*/)
[[ ${#parts[@]} -gt 0 ]] || { echo "fit-carry.sh: no .devwhl/p*/ (bash ../shared/device/stage-wheels.sh first)" >&2; exit 2; }
mapfile -t parts < <(printf '%s\n' "${parts[@]%/}" | sort -V)
last=${parts[-1]}
[[ -f $last/install.sh ]] || { echo "fit-carry.sh: $last/install.sh not found" >&2; exit 2; }
bytes() { du -cb "$@" 2>/dev/null | tail -n 1 | cut -f1; }
# one du over the whole list: xargs could split it and leave only the last batch's total
tree=$(git ls-files -co --exclude-standard -z | du -cb --files0-from=- 2>/dev/null | tail -n 1 | cut -f1)
carried=$(bytes outputs/devcache outputs/devkernels.tar.gz)
need=$((tree + carried + $(bytes "$last")))
if ((need > limit)); then
  files=("$last"/part.*)
  [[ ${#files[@]} -eq 1 ]] || { echo "fit-carry.sh: expected one part in $last" >&2; exit 1; }
  part=${files[0]}
  next=.devwhl/p$((${last##*/p} + 1))
  mkdir -p "$next"
  # the halves keep the part's name with a and b appended, so install.sh's sorted cat joins them in order
  split -n 2 -a 1 "$part" "$part"
  mv "${part}b" "$last/install.sh" "$next/"
  rm "$part"
  parts+=("$next")
  need=$((tree + carried + $(bytes "$next")))
  echo "fit-carry.sh: halved $part into $last and $next"
fi
echo "last staging call carries $((need / 1024)) KiB of $((limit / 1024))"
((need <= limit)) || { echo "fit-carry.sh: still over $mib MiB; drop stale keys from outputs/devcache (scripts/device/README.md)" >&2; exit 1; }
for p in "${parts[@]::${#parts[@]}-1}"; do
  echo "  mkdir -p /tmp/stage && cp $p/part.* /tmp/stage/            carry [\"$p\"]"
done
echo "  mkdir -p /tmp/stage && bash ${parts[-1]}/install.sh ...   carry [\"${parts[-1]}\",\"outputs/devcache\",\"outputs/devkernels.tar.gz\"]"
