"""Entry `python -m src.rl.train`: learn a bimanual policy for one (hand, clip, method, seed)."""

from omegaconf import DictConfig

from src.entry import NotBuiltError, stage_main


def job_line(cfg: DictConfig) -> str:
    return f"job hand={cfg.hand.name} clip={cfg.clip.name} method={cfg.method.name} seed={cfg.seed}"


@stage_main("train", "PPO with the virtual-object-controller curriculum (or a baseline method)")
def main(cfg: DictConfig) -> None:
    if cfg.dry_run:
        print(job_line(cfg), flush=True)
        return None
    raise NotBuiltError("training is not built yet (issue 7)")


if __name__ == "__main__":
    main()
