"""Every stage entry answers --help with its groups and rejects unknown options in one line."""

from __future__ import annotations

import pytest

ENTRIES = [
    "src.data.prepare",
    "src.retarget",
    "src.contact",
    "src.rl.train",
    "src.eval.evaluate",
    "src.eval.terms",
    "src.eval.heatmap",
    "src.sim.prebuild",
]


@pytest.mark.parametrize("module", ENTRIES)
def test_help_lists_groups(module, entry):
    r = entry(module, "--help")
    assert r.returncode == 0, r.stderr
    for group in ("hand:", "clip:", "method:", "sim:", "rl:", "eval:", "logger:"):
        assert group in r.stdout


@pytest.mark.parametrize("module", ENTRIES)
def test_unknown_hand_is_one_line(module, entry):
    r = entry(module, "hand=shadow")
    assert r.returncode == 2
    assert r.stderr.strip().count("\n") == 0 and "valid: ability, allegro" in r.stderr
