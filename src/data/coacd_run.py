"""Run one CoACD decomposition in a child process: `python -m src.data.coacd_run <in.npz> <out.npz>`.

CoACD is native code that can crash (segfault) or run for minutes on awkward input; running it in its own
process lets the caller enforce a time limit and survive a crash (it then falls back to one convex hull).
in.npz holds `vertices`, `faces` and `params` (a JSON string of run_coacd keyword arguments); out.npz gets
`vertices` (concatenated hull vertices), `faces` (per-hull indices) and `counts` (vertices, faces per hull).
"""

from __future__ import annotations

import json
import sys

import numpy as np


def main(argv: list[str]) -> int:
    import coacd

    src, dst = argv
    with np.load(src) as z:
        verts, faces, params = z["vertices"], z["faces"], json.loads(str(z["params"]))
    coacd.set_log_level("error")
    mesh = coacd.Mesh(np.ascontiguousarray(verts, np.float64), np.ascontiguousarray(faces, np.int32))
    hulls = coacd.run_coacd(mesh, **params)
    v = [np.asarray(h[0], np.float64) for h in hulls]
    f = [np.asarray(h[1], np.int64) for h in hulls]
    counts = np.array([[len(a), len(b)] for a, b in zip(v, f, strict=True)], dtype=np.int64).reshape(-1, 2)
    np.savez(dst, vertices=np.concatenate(v), faces=np.concatenate(f), counts=counts)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
