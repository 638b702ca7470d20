#!/usr/bin/env bash
# Checks that every wheel-staging call fits the 64 MiB a device call carries, and cuts the parts again when
# one does not. Each call carries the working tree (results included, which grow) beside its part of .devwhl;
# the last also carries install.sh, outputs/devcache and outputs/devkernels.tar.gz. Re-cutting joins the
# parts in the order install.sh joins them and cuts them 5 % under what a copy call allows, one folder
# each; the last call takes the final piece, or only install.sh when that piece does not fit beside the
# artifacts. Prints the calls' sizes and the staging calls to make. prepare.sh runs it last.
# CARRY_RECUT=1 cuts them again even when they fit, to the room there is now: fewer calls once the tree has
# shrunk. CARRY_LIMIT_MIB overrides the limit, CARRY_SLACK_KIB the room kept free in each call (tests).
set -euo pipefail
cd "$(dirname "$0")/../.."
mib=${CARRY_LIMIT_MIB:-64}
limit=$((mib * 1024 * 1024))
slack=$((${CARRY_SLACK_KIB:-1024} * 1024))  # the carry counts a little more than the files' bytes
shopt -s nullglob
list_folders() {  # .devwhl/p1, p2, ... in number order, into folders and last
  local found=(.devwhl/p*/)
  [[ ${#found[@]} -gt 0 ]] || { echo "fit-carry.sh: no .devwhl/p*/ (bash ../shared/device/stage-wheels.sh first)" >&2; exit 2; }
  mapfile -t folders < <(printf '%s\n' "${found[@]%/}" | sort -V)
  last=${folders[-1]}
}
list_folders
[[ -f $last/install.sh ]] || { echo "fit-carry.sh: $last/install.sh not found" >&2; exit 2; }
bytes() {  # total size of the paths that exist, 0 for none
  local have=() x
  for x in "$@"; do [[ -e $x ]] && have+=("$x"); done
  if ((${#have[@]})); then du -cb "${have[@]}" | tail -n 1 | cut -f1; else echo 0; fi
}
# one du over the whole list: xargs could split it and leave only the last batch's total
tree=$(git ls-files -co --exclude-standard -z | du -cb --files0-from=- 2>/dev/null | tail -n 1 | cut -f1)
carried=$(bytes outputs/devcache outputs/devkernels.tar.gz)
copy_room=$((limit - slack - tree))                                 # bytes of part a copy call may carry
last_room=$((copy_room - carried - $(bytes "$last/install.sh")))  # and the last call
largest_copy() {  # bytes of the largest folder a copy call carries
  local f b largest=0
  for f in "${folders[@]::${#folders[@]}-1}"; do b=$(bytes "$f"); if ((b > largest)); then largest=$b; fi; done
  echo "$largest"
}
fits() { (($(largest_copy) <= copy_room && $(bytes "$last"/part.*) <= last_room)); }
# the parts in the order the machine joins them: install.sh runs `cat /tmp/stage/part.*`, by name
mapfile -t parts < <(for f in "${folders[@]}"; do for p in "$f"/part.*; do printf '%s\t%s\n' "${p##*/}" "$p"; done; done \
  | LC_ALL=C sort | cut -f2)
((${#parts[@]})) || { echo "fit-carry.sh: no part.* in .devwhl/p*/ (bash ../shared/device/stage-wheels.sh again)" >&2; exit 2; }
dup=$(printf '%s\n' "${parts[@]##*/}" | sort | uniq -d | head -n 1)
[[ -z $dup ]] || { echo "fit-carry.sh: two folders hold $dup; they would overwrite each other in /tmp/stage" >&2; exit 2; }
if [[ -n ${CARRY_RECUT:-} ]] || ! fits; then
  ((last_room > 0)) || { echo "fit-carry.sh: the working tree and outputs/devcache leave no room for the" \
    "wheels in the last call ($((tree / 1024)) + $((carried / 1024)) KiB of $((limit / 1024))); drop stale" \
    "keys from outputs/devcache (ops/device/README.md)" >&2; exit 1; }
  work=$(mktemp -d .devwhl/recut.XXXX)
  trap 'rm -rf "$work"' EXIT
  mkdir "$work/new" "$work/old"
  # cut 5 % under the room, so that the next few commits of results do not call for another cut; uniform
  # names keep the joined order
  cat -- "${parts[@]}" | split -b $((copy_room * 95 / 100)) -d -a 3 - "$work/part."
  i=0
  for p in "$work"/part.*; do i=$((i + 1)); mkdir "$work/new/p$i"; mv "$p" "$work/new/p$i/"; done
  # the last call takes the final piece if it fits beside the artifacts, else only install.sh
  (($(bytes "$work/new/p$i"/part.*) <= last_room)) || { i=$((i + 1)); mkdir "$work/new/p$i"; }
  cp "$last/install.sh" "$work/new/p$i/"
  # swap in the new folders; interrupted here, the pieces stay in $work rather than being lost
  trap - EXIT
  mv "${folders[@]}" "$work/old/" && mv "$work/new"/p* .devwhl/ && rm -rf "$work"
  list_folders
  fits || { echo "fit-carry.sh: the parts were cut again but a call is still over $mib MiB" >&2; exit 1; }
  echo "fit-carry.sh: cut the wheels again into ${#folders[@]} staging folders (a copy call has $((copy_room / 1024)) KiB of room, the last $((last_room / 1024)))"
fi
echo "copy calls carry up to $(((tree + $(largest_copy)) / 1024)) KiB, the last $(((tree + carried + $(bytes "$last")) / 1024)) KiB, of $((limit / 1024))"
# the first call empties /tmp/stage: parts left there by an earlier cut would join in
first="rm -rf /tmp/stage && mkdir -p /tmp/stage"
for f in "${folders[@]::${#folders[@]}-1}"; do
  echo "  $first && cp $f/part.* /tmp/stage/            carry [\"$f\"]"
  first="mkdir -p /tmp/stage"
done
echo "  $first && bash $last/install.sh ...   carry [\"$last\",\"outputs/devcache\",\"outputs/devkernels.tar.gz\"]"
