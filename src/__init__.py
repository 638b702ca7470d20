"""dexmachina-open: functional retargeting of human hand-object demonstrations to dexterous robot hands.

Stages (each `python -m src.<stage>`): data.prepare -> retarget -> contact -> rl.train -> eval.evaluate
-> eval.heatmap; they exchange validated `.npz` artifacts (src/artifacts.py) and are configured by Hydra
(conf/).
"""

from omegaconf import OmegaConf


def _if_cuda(gpu_value, cpu_value):
    """Config resolver `${if_cuda:a,b}`: a when a CUDA device is visible, else b (presets that fit)."""
    import torch  # imported lazily: most commands never resolve this

    return gpu_value if torch.cuda.is_available() else cpu_value


if not OmegaConf.has_resolver("if_cuda"):
    OmegaConf.register_new_resolver("if_cuda", _if_cuda)
