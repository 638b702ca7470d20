"""Entry `python -m src.eval.evaluate <run dir or checkpoint>`: ADD-AUC of a trained policy."""

from omegaconf import DictConfig

from src.entry import NotBuiltError, stage_main


@stage_main("evaluate", "roll a policy out with the virtual controllers off and score it by ADD-AUC")
def main(cfg: DictConfig) -> None:
    raise NotBuiltError("evaluation is not built yet (issue 8)")


if __name__ == "__main__":
    main()
