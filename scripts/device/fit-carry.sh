#!/usr/bin/env bash
# Checks that every wheel-staging call fits the 64 MiB a device call carries, and cuts the parts again when
# one does not. Each call carries the working tree (results included, which grow) beside its part of .devwhl;
# the last also carries install.sh, outputs/devcache and outputs/devkernels.tar.gz. Re-cutting joins the
# parts in the order install.sh joins them and cuts them as large as a copy call allows, one folder each;
# the last call takes the final piece, or only install.sh when that piece does not fit beside the artifacts. Prints the staging calls to make. prepare.sh runs it
# last. CARRY_LIMIT_MIB overrides the limit, CARRY_SLACK_KIB the room kept free in each call (tests).
set -euo pipefail
cd "$(dirname "$0")/../.."
mib=${CARRY_LIMIT_MIB:-64}
limit=$((mib * 1024 * 1024))
slack=$((${CARRY_SLACK_KIB:-1024} * 1024))  # the carry counts a little more than the files' bytes
shopt -s nullglob
folders=(.devwhl/p*/)
[[ ${#folders[@]} -gt 0 ]] || { echo "fit-carry.sh: no .devwhl/p*/ (bash ../shared/device/stage-wheels.sh first)" >&2; exit 2; }
mapfile -t folders < <(printf '%s\n' "${folders[@]%/}" | sort -V)
last=${folders[-1]}
[[ -f $last/install.sh ]] || { echo "fit-carry.sh: $last/install.sh not found" >&2; exit 2; }
bytes() { if (($#)); then du -cb "$@" 2>/dev/null | tail -n 1 | cut -f1; else echo 0; fi; }
# one du over the whole list: xargs could split it and leave only the last batch's total
tree=$(git ls-files -co --exclude-standard -z | du -cb --files0-from=- 2>/dev/null | tail -n 1 | cut -f1)
carried=$(bytes outputs/devcache outputs/devkernels.tar.gz)
copy_room=$((limit - slack - tree))                                     # bytes of part a copy call may carry
last_room=$((copy_room - carried - $(bytes "$last/install.sh")))      # and the last call
fits() {
  local f
  for f in "${folders[@]::${#folders[@]}-1}"; do (($(bytes "$f"/part.*) <= copy_room)) || return 1; done
  (($(bytes "$last"/part.*) <= last_room))
}
if ! fits; then
  ((last_room > 0)) || { echo "fit-carry.sh: the working tree and outputs/devcache leave no room for the" \
    "wheels in the last call ($((tree / 1024)) + $((carried / 1024)) KiB of $((limit / 1024))); drop stale" \
    "keys from outputs/devcache (scripts/device/README.md)" >&2; exit 1; }
  work=$(mktemp -d .devwhl/recut.XXXX)
  trap 'rm -rf "$work"' EXIT
  # install.sh runs `cat /tmp/stage/part.*`: folder by folder, sorted names within, is that order
  for f in "${folders[@]}"; do cat "$f"/part.*; done > "$work/bundle"
  # cut 5 % under the room, so that the next few commits of results do not call for another cut; uniform
  # names keep the joined order
  split -b $((copy_room * 95 / 100)) -d -a 3 "$work/bundle" "$work/part."
  rm "$work/bundle"
  cp "$last/install.sh" "$work/"
  rm -rf "${folders[@]}"
  folders=(); i=0
  for p in "$work"/part.*; do
    i=$((i + 1)); mkdir -p ".devwhl/p$i"; mv "$p" ".devwhl/p$i/"; folders+=(".devwhl/p$i")
  done
  # the last call takes the final piece if it fits beside the artifacts, else only install.sh
  if (($(bytes ".devwhl/p$i"/part.*) > last_room)); then i=$((i + 1)); mkdir -p ".devwhl/p$i"; folders+=(".devwhl/p$i"); fi
  mv "$work/install.sh" ".devwhl/p$i/"
  echo "fit-carry.sh: cut the wheels again into $i staging folders (a copy call has $((copy_room / 1024)) KiB of room, the last $((last_room / 1024)))"
fi
need=$((tree + carried + $(bytes "${folders[-1]}")))
echo "last staging call carries $((need / 1024)) KiB of $((limit / 1024))"
for p in "${folders[@]::${#folders[@]}-1}"; do
  echo "  mkdir -p /tmp/stage && cp $p/part.* /tmp/stage/            carry [\"$p\"]"
done
echo "  mkdir -p /tmp/stage && bash ${folders[-1]}/install.sh ...   carry [\"${folders[-1]}\",\"outputs/devcache\",\"outputs/devkernels.tar.gz\"]"
