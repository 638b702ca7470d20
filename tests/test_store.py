"""The artifact store (src/app/store.py): one place decides where each artifact lives and when it is built,
and one store loads each artifact once, however many environments and evaluations a run builds."""

from __future__ import annotations

from collections import Counter

from src import artifacts
from src.app.env import make_env
from src.app.store import Store


def test_a_store_loads_each_artifact_once(compose, stage_outputs, monkeypatch):
    cfg = compose(f"paths.outputs={stage_outputs}", "sim=cpu", "device=cpu")
    built = Store(cfg).contacts()  # the session's artifacts (built by whichever test asks first)
    loads: Counter[str] = Counter()
    real = artifacts.load

    def counting(path, kind):
        loads[kind] += 1
        return real(path, kind)

    monkeypatch.setattr(artifacts, "load", counting)
    store = Store(cfg)
    train, evaluation = make_env(store, 2), make_env(store, 3)  # as training builds its two environments
    assert (train.num_envs, evaluation.num_envs) == (2, 3)
    assert loads == {"demo": 1, "retarget": 1, "contacts": 1}, loads
    assert store.contacts().path == built.path and store.demo() is store.demo()


def test_artifact_paths_name_kind_hand_clip_and_key(compose, stage_outputs):
    store = Store(compose(f"paths.outputs={stage_outputs}", "sim=cpu", "device=cpu"))
    cache = stage_outputs / "cache"
    ret, con, demo = store.retarget(), store.contacts(), store.demo()
    assert ret.path == cache / "retarget" / "allegro" / f"lidbox-0-100-{ret.key}.npz"
    assert con.path == cache / "contacts" / "allegro" / f"lidbox-0-100-{con.key}.npz"
    assert demo.path.parent == cache / "demo" and demo.path.name.endswith(f"-{demo.key}.npz")
    assert con.provenance.inputs == {"demo": demo.key, "retarget": ret.key}


def test_a_given_demo_is_the_demo_of_every_stage(compose, stage_outputs, tmp_path):
    """`retarget.demo=<file>` replaces the clip's demo for the whole run (retarget, contacts, environment),
    and names the artifacts after the demo's own clip; a missing file is one clear error."""
    import pytest

    from src.errors import StageError

    base = Store(compose(f"paths.outputs={stage_outputs}")).demo()
    store = Store(compose(f"paths.outputs={stage_outputs}", f"retarget.demo={base.path}"))
    assert store.demo().path == base.path and store.clip_name() == base.meta["clip"]
    with pytest.raises(StageError, match="retarget.demo: no such file"):
        Store(compose(f"retarget.demo={tmp_path / 'none.npz'}")).demo()
