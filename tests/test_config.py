"""Config composition for every group option, clip strings, and command-line overrides."""

from __future__ import annotations

import pytest
from conftest import ROOT

from src.data.clips import parse_clip
from src.entry import FILE_GROUPS, check_group_overrides, group_options


@pytest.mark.parametrize("group", FILE_GROUPS)
def test_every_group_option_composes_into_the_typed_settings(compose, group):
    """Each option of each group composes, and every node with a settings class (src/app/config.py SECTIONS,
    the terminations, the method's curriculum) matches it key for key: no key unknown, none missing."""
    from src.app.config import SECTIONS, section, validate
    from src.rl.curriculum import make_curriculum

    options = group_options(group)
    assert options, f"conf/{group}/ is empty"
    for option in options:
        cfg = compose(f"{group}={option}")
        assert cfg[group].name == option
        for key in SECTIONS:
            section(cfg, key)
        validate(cfg)  # every section, and no unknown top-level key
        make_curriculum(section(cfg, "method").curriculum, int(cfg.rl.max_epochs), 99)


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


def env_of(cfg):
    from src.app.config import plain

    return plain(cfg.env)


def test_method_presets_compose_into_env(compose):
    ours = env_of(compose("method=ours"))
    t = ours["terminations"]
    assert (t["early_task"], t["max_object_error"], t["max_keypoint_error"]) == (0.6, 0.0, 0.0)  # reference
    assert ours["virtual_controller"]["kind"] == "pd" and ours["rewards"]["mask_zero_contact"] is True
    weld = env_of(compose("method=ours_weld"))  # the former `ours`, a named preset
    assert weld["virtual_controller"]["kind"] == "weld" and weld["rewards"]["mask_zero_contact"] is False
    assert (weld["terminations"]["max_object_error"], weld["terminations"]["early_task"]) == (0.05, 0.5)
    off = env_of(compose("method=task_aux", "env.terminations.max_keypoint_error=0.1"))["terminations"]
    assert off["max_keypoint_error"] == 0.1 and off["early_task"] == 0.6
    objdex = env_of(compose("method=objdex"))["rewards"]
    assert objdex["weights"]["imitation"] == 0.0 and objdex["task_betas"] == [1.0, 20.0, 5.0]
    assert env_of(compose("method=kinematic"))["actions"]["mode"] == "kinematic"
    # a command-line value wins over the method's own (Hydra applies overrides after composition)
    mine = env_of(compose("method=objdex", "env.rewards.task_betas=[2.0,20.0,5.0]"))["rewards"]
    assert mine["task_betas"] == [2.0, 20.0, 5.0] and mine["weights"]["imitation"] == 0.0
    for method in group_options("method"):  # a method holds its name, learn and curriculum, nothing else
        assert set(compose(f"method={method}").method) == {"name", "learn", "curriculum"}, method


def test_every_method_builds_its_settings(compose):
    from src.app.config import section
    from src.rl.curriculum import make_curriculum

    for method in group_options("method"):
        cfg = compose(f"method={method}")
        e = section(cfg, "env")
        assert e.terminations.config(0.95).drop_below == pytest.approx(0.95 - e.terminations.drop_below)
        c = make_curriculum(section(cfg, "method").curriculum, 1000, 99)
        assert (c is None) == (method in ("task_aux", "objdex", "kinematic")), method


def test_unknown_settings_are_refused_by_name(compose):
    from src.app.config import section, validate
    from src.app.env import ppo_config
    from src.rl.curriculum import make_curriculum
    from src.settings import SettingsError

    with pytest.raises(SettingsError, match="rl.ppo.minibatchez is not a setting"):
        ppo_config(compose("+rl.ppo.minibatchez=3"))
    with pytest.raises(SettingsError, match="env.rewards.beta is not a setting"):
        section(compose("+env.rewards.beta=3"), "env")
    with pytest.raises(SettingsError, match="eval.episodez is not a setting"):
        validate(compose("+eval.episodez=3"))
    with pytest.raises(SettingsError, match="method.curriculum.decay_rate is not a setting"):
        c = section(compose("+method.curriculum.decay_rate=3"), "method").curriculum
        make_curriculum(c, 1000, 99)
    with pytest.raises(SettingsError, match="sim.scene.support.hight is not a setting"):
        section(compose("+sim.scene.support.hight=1"), "sim")
    with pytest.raises(SettingsError, match="retarget.position_weights.tips is missing"):
        section(compose("~retarget.position_weights.tips"), "retarget")


def test_unknown_hand_keys_are_refused_by_name(compose):
    """A hand yaml is read by its own code (src.sim.handmodel, the hand builder), which refuses a key none of
    them reads, at the top, in a side, or in a nested node, by its dotted name and its yaml."""
    from src.app.config import plain, validate
    from src.settings import SettingsError
    from src.sim.handmodel import load_hand
    from src.sim.settings import check_keys

    for override, key in [
        ("+hand.foo=1", "hand.foo"),
        ("+hand.gains.finger.kq=1", "hand.gains.finger.kq"),
        ("+hand.left.retarget.origin=x", "hand.left.retarget.origin"),
        ("+hand.right.tips=[a]", "hand.right.tips"),
    ]:
        cfg = compose(override)
        with pytest.raises(SettingsError, match=rf"^{key} is not a hand setting \(conf/hand/allegro.yaml; expected"):
            validate(cfg)
        with pytest.raises(SettingsError, match=rf"^{key} is not"):
            load_hand(cfg.hand)
    check_keys(plain(compose().hand))  # the shipped yaml passes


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


def test_a_run_saved_before_the_env_group_reads_as_today(compose, tmp_path):
    """A run directory's config.yaml from before method presets wrote env.* (its method kept its own
    rewards and actions) is upgraded when it is evaluated: the method's values land in env."""
    from omegaconf import OmegaConf

    from src.app.config import plain, section, upgrade_run_config

    now = compose("method=objdex")
    old = OmegaConf.create(plain(now))
    old.method.rewards = {"weights": dict(old.env.rewards.weights), "task_betas": [1.0, 20.0, 5.0]}
    old.env.rewards.weights.contact, old.env.rewards.task_betas = 3.0, [10.0, 1.0, 5.0]
    old.method.actions = {"mode": "kinematic"}
    del old.env["name"]
    new = upgrade_run_config(old)
    assert set(new.method) == {"name", "learn", "curriculum"}
    e = section(new, "env")
    assert (e.name, e.actions.mode, e.rewards.task_betas, e.rewards.weights.contact) == (
        "default",
        "kinematic",
        (1.0, 20.0, 5.0),
        0.0,
    )
    assert upgrade_run_config(now) is now  # today's layout is left as it is
    reference = ROOT / "results" / "h200-2026-12-22-reference" / "ours-allegro-lidbox-0-100-seed0" / "config.yaml"
    assert section(upgrade_run_config(OmegaConf.load(reference)), "env").virtual_controller.kind == "pd"


def test_a_run_saved_before_the_minibatch_settings_reads_as_it_trained():
    """Runs from before rl.ppo.shuffle and rl.ppo.advantage_norm trained on shuffled minibatches with the
    advantages normalised per minibatch (TorchRL's loss): their configs read so, and type as today's."""
    from omegaconf import OmegaConf

    from src.app.config import section, upgrade_run_config

    run = ROOT / "results" / "h200-2026-12-24-reference-5"
    saved = OmegaConf.load(next(run.glob("*/config.yaml")))
    assert "shuffle" not in saved.rl.ppo
    ppo = section(upgrade_run_config(saved), "rl").ppo
    assert (ppo.shuffle, ppo.advantage_norm, ppo.minibatches) == (True, "minibatch", 2)


def test_typed_settings_keep_values_as_given_and_refuse_null_nodes(compose):
    """Values reach the settings as the config gives them (an integer stays an integer, so provenance keys
    hash what they hashed before the settings were typed); a required node set to null is refused by name,
    and so is a pool of contacts that is not a positive integer."""
    from src.app.config import section
    from src.config_checks import ConfigValueError, check
    from src.settings import SettingsError

    d = section(compose(), "data")
    assert d.coacd.timeout_s == 180 and isinstance(d.coacd.timeout_s, int)
    assert d.synthetic.lid_deg == (60, 85) and d.object.density == 500.0
    assert section(compose(), "rl").ppo.epochs == "auto" and section(compose(), "rl").ppo.hidden == (512, 512, 256, 128)
    with pytest.raises(SettingsError, match="sim.warp must be a mapping of settings, got null"):
        section(compose("sim.warp=null"), "sim")
    with pytest.raises(ConfigValueError, match="sim.warp.nconmax"):
        check(compose("sim.warp.nconmax=null"))


def test_choice_options_are_checked_where_the_config_has_them(compose):
    """Every option of `CHOICES` is a key of the composed config (a renamed key would leave its check
    with nothing to read), every method preset and sim group passes, and a name none of the stages reads
    is refused by key, with the names it may take."""
    from src.app.config import CHOICES
    from src.config_checks import ConfigValueError, check, matches

    for method in ("ours", "ours_weld", "objdex", "task_aux", "kinematic", "maniptrans"):
        for sim in ("auto", "cpu", "warp"):
            cfg = compose(f"method={method}", f"sim={sim}")
            check(cfg, choices=CHOICES)
            for pattern, _ in CHOICES:
                assert [k for k, _ in matches(cfg, pattern)] == [pattern], (method, sim, pattern)
    with pytest.raises(ConfigValueError, match=r"^method.curriculum.type: expected one of none, virtual_controller, "):
        check(compose("method.curriculum.type=linear"), choices=CHOICES)
    with pytest.raises(ConfigValueError, match=r"^sim.integrator: expected one of euler, implicit, implicitfast, rk4"):
        check(compose("sim.integrator=7"), choices=CHOICES)
