"""The integer-range sweep syntax (seed=0-4) on top of Hydra's native sweeps, and the dry-run contract."""

from __future__ import annotations

import pytest

from hydra_plugins.dexmachina_plugins.range_sweeper import expand_ranges


def test_expand_ranges_unit():
    assert expand_ranges(["0-4"]) == [0, 1, 2, 3, 4]
    assert expand_ranges(["0-4", 7]) == [0, 1, 2, 3, 4, 7]
    assert expand_ranges(["ketchup-0-100", "a"]) == ["ketchup-0-100", "a"]
    assert expand_ranges([3]) == [3]
    with pytest.raises(ValueError, match="empty"):
        expand_ranges(["5-2"])


def dry_jobs(entry, *overrides: str) -> list[str]:
    r = entry("src.rl.train", "-m", *overrides, "dry_run=true")
    assert r.returncode == 0, r.stderr
    return [ln for ln in r.stdout.splitlines() if ln.startswith("job ")]


@pytest.mark.slow  # 20 jobs, each composed twice by Hydra's sweeper: 15-20 s even in this process
def test_readme_sweep_gives_20_distinct_jobs(entry):
    jobs = dry_jobs(entry, "hand=allegro,schunk", "method=ours,objdex", "seed=0-4")
    assert len(jobs) == 20 and len(set(jobs)) == 20
    assert "job hand=schunk clip=lidbox-0-100 method=objdex seed=4" in jobs


def test_range_mixed_with_values_and_native_syntax(entry):
    assert [j.split("seed=")[1] for j in dry_jobs(entry, "seed=0-2,7")] == ["0", "1", "2", "7"]
    assert [j.split("seed=")[1] for j in dry_jobs(entry, "seed=range(0,3)")] == ["0", "1", "2"]
    jobs = dry_jobs(entry, "clip=lidbox-0-100,booklet-0-300")  # dashes inside clip names are not ranges
    assert [j.split()[2] for j in jobs] == ["clip=lidbox-0-100", "clip=booklet-0-300"]


def test_single_dry_run_line(entry):
    r = entry("src.rl.train", "hand=schunk", "seed=3", "dry_run=true")
    assert r.returncode == 0, r.stderr
    assert r.stdout.strip().splitlines()[-1] == "job hand=schunk clip=lidbox-0-100 method=ours seed=3"


def test_failed_jobs_do_not_stop_the_sweep(entry):
    # Both jobs fail (objects without demonstration data: no data.root): both must still run and be reported.
    r = entry("src.rl.train", "-m", "clip=ketchup-0-10,mixer-0-10")
    assert r.returncode == 1
    assert "2 job(s) failed:" in r.stderr
    assert "clip=ketchup-0-10: StageError" in r.stderr and "clip=mixer-0-10: StageError" in r.stderr
