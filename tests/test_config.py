"""Config composition for every group option, clip strings, and command-line overrides."""

from __future__ import annotations

import pytest

from src.data.clips import parse_clip
from src.entry import FILE_GROUPS, check_group_overrides, group_options


@pytest.mark.parametrize("group", FILE_GROUPS)
def test_every_group_option_composes(compose, group):
    options = group_options(group)
    assert options, f"conf/{group}/ is empty"
    for option in options:
        cfg = compose(f"{group}={option}")
        assert cfg[group].name == option


def test_defaults_and_overrides(compose):
    cfg = compose()
    assert (cfg.hand.name, cfg.clip.name, cfg.method.name, cfg.seed) == ("allegro", "lidbox-0-100", "ours", 0)
    cfg = compose("hand=schunk", "rl.num_envs=8192", "seed=3", "clip=ketchup-30-230-s02")
    assert (cfg.hand.name, cfg.rl.num_envs, cfg.seed) == ("schunk", 8192, 3)
    assert (cfg.clip.obj, cfg.clip.start, cfg.clip.end, cfg.clip.subject, cfg.clip.use) == (
        "ketchup",
        30,
        230,
        "s02",
        "u01",
    )
    assert cfg.run.dir == "outputs/runs/default/schunk/ketchup-30-230/ours/seed3-rl.num_envs_8192"


def test_method_settings_take_precedence_over_env(compose):
    from src.rl.setup import env_settings

    ours = env_settings(compose("method=ours"))
    t = ours["terminations"]
    assert (t["early_task"], t["max_object_error"], t["max_keypoint_error"]) == (0.6, 0.0, 0.0)  # reference
    assert ours["virtual_controller"]["kind"] == "pd" and ours["rewards"]["mask_zero_contact"] is True
    weld = env_settings(compose("method=ours_weld"))  # the former `ours`, a named preset
    assert weld["virtual_controller"]["kind"] == "weld" and weld["rewards"]["mask_zero_contact"] is False
    assert (weld["terminations"]["max_object_error"], weld["terminations"]["early_task"]) == (0.05, 0.5)
    off = env_settings(compose("method=task_aux", "env.terminations.max_keypoint_error=0.1"))["terminations"]
    assert off["max_keypoint_error"] == 0.1 and off["early_task"] == 0.6
    objdex = env_settings(compose("method=objdex"))["rewards"]
    assert objdex["weights"]["imitation"] == 0.0 and objdex["task_betas"] == [1.0, 20.0, 5.0]


def test_every_method_builds_its_settings(compose):
    from src.rl.setup import env_settings, ppo_config, reward_config, termination_config
    from src.rl.train import make_curriculum

    for method in group_options("method"):
        cfg = compose(f"method={method}")
        e = env_settings(cfg)
        reward_config(e), termination_config(e, 0.95), ppo_config(cfg.rl)
        c = make_curriculum(cfg.method, 1000, 99)
        assert (c is None) == (method in ("task_aux", "objdex", "kinematic")), method


def test_unknown_settings_are_refused_by_name(compose):
    from src.rl.setup import env_settings, ppo_config, reward_config
    from src.settings import SettingsError

    with pytest.raises(SettingsError, match="rl.ppo.minibatchez is not a setting"):
        ppo_config(compose("+rl.ppo.minibatchez=3").rl)
    with pytest.raises(SettingsError, match="env.rewards.beta is not a setting"):
        reward_config(env_settings(compose("+env.rewards.beta=3")))


def test_sim_presets_inherit(compose):
    for backend in ("warp", "cpu"):
        cfg = compose(f"sim={backend}")
        assert cfg.sim.backend == backend and cfg.sim.substeps == 2


def test_clip_strings():
    c = parse_clip("waffleiron-0-300")
    assert (c.obj, c.start, c.end, c.subject, c.use, c.num_frames) == (
        "waffleiron",
        0,
        300,
        "s01",
        "u01",
        300,
    )
    assert parse_clip("notebook-10-20-s02-u03").sequence == "notebook_use_03"
    for bad in ("ketchup", "ketchup-100-50", "Ketchup-0-1", "ketchup-0-10-x01"):
        with pytest.raises(ValueError, match="clip"):
            parse_clip(bad)


def test_unknown_options_are_one_line_listing_valid_names():
    msg = check_group_overrides(["hand=allegro,shadow"])
    assert msg == "unknown hand 'shadow'; valid: " + ", ".join(group_options("hand"))
    assert {"allegro", "schunk", "inspire", "xhand", "ability", "dexrobot"} <= set(group_options("hand"))
    assert "not of the form" in check_group_overrides(["clip=ketchup"])
    assert check_group_overrides(["hand=allegro", "seed=0-4", "rl.num_envs=8"]) is None
