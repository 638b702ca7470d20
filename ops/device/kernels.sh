#!/usr/bin/env bash
# Unpack the kernels prebuilt on the CPU (prepare.sh -> outputs/devkernels.tar.gz, carried along) into this
# machine's Warp kernel cache, so the runs load them instead of compiling (127-203 s for one hand on a fresh
# H100). Without the archive, or for kernels it lacks, the runs compile as before. Prints what it did.
set -uo pipefail
cd "$(dirname "$0")/../.."
archive=outputs/devkernels.tar.gz
[[ -f $archive ]] || { echo "[kernels] no $archive: the kernels compile on this machine"; exit 0; }
cache=${WARP_CACHE_PATH:-$HOME/.cache/warp}
# Warp keeps one cache folder per version: binaries built with another Warp than this machine's are never
# looked at, so say so instead of letting the runs compile silently
want=$(python -c "import warp; print(warp.config.version)" 2>/dev/null) || want=unknown
have=$(tar tzf "$archive" | sed -n 's|^\./\([^/]*\)/.*|\1|p' | sort -u | paste -sd' ')
[[ " $have " == *" $want "* ]] || echo "[kernels] warning: $archive holds kernels for Warp $have, this machine runs Warp $want: they will compile here"
mkdir -p "$cache" && tar xzf "$archive" -C "$cache" || { echo "kernels.sh: could not unpack $archive into $cache" >&2; exit 1; }
echo "[kernels] $(tar tzf "$archive" | grep -c '\.meta$') prebuilt module variants unpacked into $cache"
