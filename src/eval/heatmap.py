"""Entry `python -m src.eval.heatmap`: the hand x clip ADD-AUC heatmap of every eval result."""

from omegaconf import DictConfig

from src.entry import NotBuiltError, stage_main


@stage_main("heatmap", "collect eval results and draw the hand x clip ADD-AUC heatmap and tables")
def main(cfg: DictConfig) -> None:
    raise NotBuiltError("the heatmap is not built yet (issue 8)")


if __name__ == "__main__":
    main()
