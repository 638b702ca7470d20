"""Checkpoints written in the background: a snapshot taken when asked, one write at a time, errors raised."""

from __future__ import annotations

from collections import OrderedDict

import pytest
import torch

from src.errors import StageError
from src.rl import checkpoint as ckpt


def test_a_background_write_keeps_the_state_it_was_given(tmp_path):
    saver = ckpt.BackgroundSaver()
    weights = torch.zeros(1000)
    state = OrderedDict(w=weights, nested={"steps": [torch.ones(3), 7]})
    state._metadata = {"": {"version": 1}}  # what a module's state dict carries
    saver.save(tmp_path / "a.pt", state)
    weights += 5.0  # training goes on changing its tensors in place
    state["nested"]["steps"][0].zero_()
    saver.save(tmp_path / "b.pt", state)  # waits for a.pt first
    saver.close()
    a, b = ckpt.load(tmp_path / "a.pt"), ckpt.load(tmp_path / "b.pt")
    assert (a["w"] == 0).all() and (a["nested"]["steps"][0] == 1).all() and a["nested"]["steps"][1] == 7
    assert (b["w"] == 5).all() and (b["nested"]["steps"][0] == 0).all()
    assert isinstance(a, OrderedDict) and a._metadata == {"": {"version": 1}}
    assert not list(tmp_path.glob(".*"))  # no temporary file left


def test_a_failed_background_write_is_raised_or_logged(tmp_path, caplog):
    blocked = tmp_path / "file"
    blocked.write_text("not a folder")
    saver = ckpt.BackgroundSaver()
    saver.save(blocked / "last.pt", {"x": torch.zeros(1)})
    with pytest.raises(OSError):
        saver.wait()
    saver.save(blocked / "last.pt", {"x": torch.zeros(1)})
    saver.wait(quiet=True)  # another error is on its way up: this one is logged
    assert "a checkpoint could not be written" in caplog.text
    saver.close()
    with pytest.raises(StageError, match="no such checkpoint"):
        ckpt.load(blocked / "last.pt")
