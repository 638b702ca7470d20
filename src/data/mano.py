"""A small numpy MANO forward pass for ARCTIC raw `.mano.npy` hands (the user's MANO model files).

It reproduces what ARCTIC's smplx MANO layer computes (use_pca=False, flat_hand_mean=False):
    v_shaped = v_template + shapedirs . betas;  J = J_regressor . v_shaped          (16 joints)
    pose = [global_orient, hand_pose + hands_mean]  (16 x 3 axis-angle; ARCTIC's `pose` is relative
        to the mean hand, so the mean is added back)
    v_posed = v_shaped + posedirs . (R_1..15 - I)   (pose blend shapes)
    linear blend skinning along kintree_table; the global rotation pivots about J0(betas);
    then `trans` is added to joints and vertices.
Joints are the 16 posed MANO joints followed by the fingertip vertices 744 (thumb), 320 (index),
443 (middle), 554 (ring), 671 (pinky), i.e. ARCTIC's 21-joint order. Metres.

MANO_{LEFT,RIGHT}.pkl hold chumpy objects; `load_mano_model` reads them with a restricted unpickler that
turns chumpy arrays into numpy arrays, so chumpy is never needed and nothing else can be instantiated.
"""

from __future__ import annotations

import os
import pickle
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np
import scipy.sparse

from src.data.rotations import aa_to_mat
from src.errors import StageError

TIP_VERTICES = (744, 320, 443, 554, 671)  # thumb, index, middle, ring, pinky
MODEL_FILES = {"left": "MANO_LEFT.pkl", "right": "MANO_RIGHT.pkl"}
REQUIRED = ("v_template", "shapedirs", "posedirs", "J_regressor", "weights", "kintree_table", "hands_mean")


try:  # numpy >= 2 moved the array reconstruction helpers
    from numpy._core import multiarray as _multiarray
except ImportError:  # pragma: no cover
    from numpy.core import multiarray as _multiarray

_NUMPY_NAMES = {
    "ndarray": np.ndarray,
    "dtype": np.dtype,
    "_reconstruct": _multiarray._reconstruct,
    "scalar": _multiarray.scalar,
}


class _ChumpyStub:
    """Stands in for any chumpy class while unpickling; keeps the pickled state."""

    def __init__(self, *args: Any, **kwargs: Any) -> None:
        self.state: Any = None

    def __setstate__(self, state: Any) -> None:
        self.state = state


class _SafeUnpickler(pickle.Unpickler):
    """Allows numpy arrays, scipy sparse matrices and chumpy stubs; refuses everything else."""

    def find_class(self, module: str, name: str) -> Any:
        if module.startswith("chumpy"):
            return _ChumpyStub
        if module.startswith("scipy.sparse"):
            cls = getattr(scipy.sparse, name, None)
            if isinstance(cls, type):
                return cls
        if module.split(".")[0] == "numpy" and name in _NUMPY_NAMES:
            return _NUMPY_NAMES[name]
        if (module, name) in (("copy_reg", "_reconstructor"), ("copyreg", "_reconstructor")):
            import copyreg

            return copyreg._reconstructor
        if (module, name) in (("__builtin__", "object"), ("builtins", "object")):
            return object
        if (module, name) == ("_codecs", "encode"):  # how protocol-2 pickles from Python 3 store bytes
            import codecs

            return codecs.encode
        raise pickle.UnpicklingError(f"refusing to load {module}.{name}")


def _plain(x: Any) -> Any:
    """Chumpy stubs -> numpy arrays (their value lives in state['x'] or is the state itself)."""
    if isinstance(x, _ChumpyStub):
        st = x.state
        if isinstance(st, dict):
            for key in ("x", "_x", "a"):
                if key in st:
                    return _plain(st[key])
        return np.asarray(st)
    return x


@dataclass(frozen=True)
class ManoModel:
    v_template: np.ndarray  # (778, 3)
    shapedirs: np.ndarray  # (778, 3, 10)
    posedirs: np.ndarray  # (778, 3, 135)
    j_regressor: np.ndarray  # (16, 778)
    weights: np.ndarray  # (778, 16)
    parents: np.ndarray  # (16,), -1 for the root
    hands_mean: np.ndarray  # (45,)


def load_mano_model(path: str | os.PathLike) -> ManoModel:
    """Read a MANO pkl (chumpy or plain); StageError naming the file and the missing or bad field."""
    path = Path(path)
    if not path.is_file():
        raise StageError(
            f"{path}: MANO model file not found (data.mano_dir must hold MANO_LEFT.pkl and MANO_RIGHT.pkl)"
        )
    try:
        with open(path, "rb") as f:
            raw = _SafeUnpickler(f, encoding="latin1").load()
    except (pickle.UnpicklingError, EOFError, AttributeError, ValueError, TypeError) as e:
        raise StageError(f"{path}: not a readable MANO model pickle ({e})") from None
    if not isinstance(raw, dict):
        raise StageError(f"{path}: not a MANO model (expected a dict, found {type(raw).__name__})")
    missing = [k for k in REQUIRED if k not in raw]
    if missing:
        raise StageError(f"{path}: MANO model lacks field '{missing[0]}'")
    d = {k: _plain(v) for k, v in raw.items()}
    jr = d["J_regressor"]
    jr = np.asarray(jr.todense() if scipy.sparse.issparse(jr) else jr, dtype=np.float64)
    model = ManoModel(
        v_template=np.asarray(d["v_template"], np.float64),
        shapedirs=np.asarray(d["shapedirs"], np.float64),
        posedirs=np.asarray(d["posedirs"], np.float64),
        j_regressor=jr,
        weights=np.asarray(d["weights"], np.float64),
        parents=np.asarray(d["kintree_table"], np.int64)[0].copy(),
        hands_mean=np.asarray(d["hands_mean"], np.float64).reshape(-1),
    )
    shapes = {
        "v_template": (model.v_template.shape, (778, 3)),
        "shapedirs": (model.shapedirs.shape[:2], (778, 3)),
        "posedirs": (model.posedirs.shape, (778, 3, 135)),
        "J_regressor": (model.j_regressor.shape, (16, 778)),
        "weights": (model.weights.shape, (778, 16)),
        "hands_mean": (model.hands_mean.shape, (45,)),
    }
    for name, (got, want) in shapes.items():
        if tuple(got) != want:
            raise StageError(f"{path}: MANO field '{name}' has shape {tuple(got)}, expected {want}")
    model.parents[0] = -1  # stored as 2**32 - 1 in the pkl
    return model


def mano_forward(
    model: ManoModel, rot: np.ndarray, pose: np.ndarray, trans: np.ndarray, betas: np.ndarray
) -> tuple[np.ndarray, np.ndarray]:
    """Joints (T, 21, 3) and vertices (T, 778, 3) for global orient (T, 3), pose (T, 45) relative to the
    mean hand, translation (T, 3) and betas (10,) or (T, 10)."""
    t = len(rot)
    betas = np.broadcast_to(
        np.asarray(betas, np.float64).reshape(-1, model.shapedirs.shape[2]), (t, model.shapedirs.shape[2])
    )
    v_shaped = model.v_template + np.einsum("vck,tk->tvc", model.shapedirs, betas)  # (T, 778, 3)
    j_rest = np.einsum("jv,tvc->tjc", model.j_regressor, v_shaped)  # (T, 16, 3)
    full = np.concatenate([rot, pose + model.hands_mean], axis=1).reshape(t, 16, 3)
    rmat = aa_to_mat(full)  # (T, 16, 3, 3)
    pose_feat = (rmat[:, 1:] - np.eye(3)).reshape(t, 135)
    v_posed = v_shaped + np.einsum("vck,tk->tvc", model.posedirs, pose_feat)
    # Rigid transforms of each joint along the kinematic tree.
    g = np.zeros((t, 16, 4, 4))
    g[:, :, 3, 3] = 1.0
    for j in range(16):
        par = model.parents[j]
        local = np.zeros((t, 4, 4))
        local[:, :3, :3] = rmat[:, j]
        local[:, :3, 3] = j_rest[:, j] - (j_rest[:, par] if par >= 0 else 0.0)
        local[:, 3, 3] = 1.0
        g[:, j] = local if par < 0 else g[:, par] @ local
    joints16 = g[:, :, :3, 3]
    a = g.copy()
    a[:, :, :3, 3] -= np.einsum("tjab,tjb->tja", g[:, :, :3, :3], j_rest)  # transforms relative to rest joints
    skin = np.einsum("vj,tjab->tvab", model.weights, a)  # (T, 778, 4, 4)
    verts = np.einsum("tvab,tvb->tva", skin[..., :3, :3], v_posed) + skin[..., :3, 3]
    verts = verts + trans[:, None, :]
    joints = np.concatenate([joints16 + trans[:, None, :], verts[:, list(TIP_VERTICES)]], axis=1)
    return joints, verts
