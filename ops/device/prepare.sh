#!/usr/bin/env bash
# Build (on the CPU) every stage artifact the GPU runs read, into outputs/devcache, and every hand's MuJoCo
# Warp kernels for the GPU (sm_90 cubins, see conf prebuild:), packed into outputs/devkernels.tar.gz.
set -euo pipefail
cd "$(dirname "$0")/../.."
# Kernels load only under the Warp and MuJoCo Warp that built them: build with the versions staged for the
# device (.devwhl, from ../shared/device/stage-wheels.sh), which may be older than what pip gives here
if compgen -G ".devwhl/p*/part.*" > /dev/null; then
  staged=$(cat .devwhl/p*/part.* | tar t | sed -n 's#^wheels/\(warp_lang\|mujoco_warp\)-\([^-]*\)-.*#\1==\2#p' \
    | tr _ - | sort | paste -sd' ')
  here=$(python -m pip freeze 2>/dev/null | grep -iE '^(warp-lang|mujoco-warp)==' | tr A-Z a-z | sort | paste -sd' ')
  [[ $staged == "$here" ]] || { echo "prepare.sh: the device gets $staged but this Python has $here;" \
    "kernels built here would not load there: pip install $staged" >&2; exit 1; }
fi
hands=${HANDS:-"allegro schunk inspire"}
clips=${CLIPS:-"lidbox-0-100 lidbox-0-300"}
for h in $hands; do
  for c in $clips; do
    python -m src.contact hand=$h clip=$c paths.cache=outputs/devcache sim=cpu | tail -n 1
  done
done
du -sh outputs/devcache
# kernels: the clips of one object share them, so one clip per hand (3 minutes for the first on 2 cores,
# 0.5-1.5 for each further one: most modules are shared)
for h in $hands; do
  python -m src.sim.prebuild hand=$h clip=${clips%% *} paths.cache=outputs/devcache prebuild.cache=outputs/devkernels \
    2>&1 | tail -n 1
done
# only what loading needs: binaries and metadata (not the CUDA sources or the link-time inputs)
tar czf outputs/devkernels.tmp.tar.gz -C outputs/devkernels --exclude='*.cu' --exclude='lto' . \
  && mv outputs/devkernels.tmp.tar.gz outputs/devkernels.tar.gz
du -sh outputs/devkernels.tar.gz
# the last staging call carries the wheels' last part beside all of this: check that it fits the 64 MiB
if compgen -G ".devwhl/p*/install.sh" > /dev/null; then bash ops/device/fit-carry.sh; fi
