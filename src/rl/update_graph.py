"""The PPO update's minibatch steps recorded as CUDA graphs and replayed: forward, loss, backward, gradient
clipping and a fused, capturable Adam step, one launch per minibatch instead of a few hundred.

The minibatches are contiguous slices of the flat batch (rl_games' order, `rl.ppo.shuffle: false`), so a
minibatch is a fixed view of a static copy of the batch: one graph per slice, replayed once per mini-epoch.
The learning rate is a device tensor that the Adam step reads and the KL rule rewrites in place
(`PPO._adapt_lr`), so nothing is read back to the host until the update's statistics at its end.

Recording needs a few warm-up steps (autograd, cuBLAS and the optimiser's state are set up lazily), and
those steps change the weights: the parameters and the optimiser's state are copied before them and put
back after, so the first replayed step starts from exactly where an eager update would.
"""

from __future__ import annotations

from collections.abc import Callable

import torch

WARMUP_STEPS = 2


class CapturedSteps:
    """`step(mb) -> (T,) statistics` for the slices of a flat batch, replayed from one CUDA graph each."""

    def __init__(self, step: Callable[[dict[str, torch.Tensor]], torch.Tensor], params: list, optim, mb: int):
        self.step, self.params, self.optim, self.mb = step, params, optim, mb
        self.static: dict[str, torch.Tensor] | None = None
        self.graphs: list[tuple[torch.cuda.CUDAGraph, torch.Tensor]] = []

    def matches(self, data: dict[str, torch.Tensor]) -> bool:
        s = self.static
        return s is not None and s.keys() == data.keys() and all(s[k].shape == v.shape for k, v in data.items())

    def load(self, data: dict[str, torch.Tensor]) -> int:
        """Copy a flat batch into the graphs' inputs (recording them first if its shapes are new); returns
        the number of slices."""
        if not self.matches(data):
            self._record(data)
        for k, v in data.items():
            self.static[k].copy_(v)
        return len(self.graphs)

    def replay(self, i: int) -> torch.Tensor:
        """Run slice i's step; returns its statistics (a static tensor the next replay of i overwrites)."""
        graph, out = self.graphs[i]
        graph.replay()
        return out

    def _slice(self, i: int) -> dict[str, torch.Tensor]:
        return {k: v[i * self.mb : (i + 1) * self.mb] for k, v in self.static.items()}

    def _record(self, data: dict[str, torch.Tensor]) -> None:
        self.graphs.clear()
        self.static = {k: v.clone() for k, v in data.items()}
        n = next(iter(data.values())).shape[0] // self.mb
        saved = self._snapshot()
        side = torch.cuda.Stream()
        side.wait_stream(torch.cuda.current_stream())
        with torch.cuda.stream(side):
            for _ in range(WARMUP_STEPS):
                self.step(self._slice(0))
        torch.cuda.current_stream().wait_stream(side)
        self._restore(saved)
        for i in range(n):
            graph = torch.cuda.CUDAGraph()
            self.optim.zero_grad(set_to_none=True)  # the graph allocates the gradients it writes
            with torch.cuda.graph(graph):
                out = self.step(self._slice(i))
            self.graphs.append((graph, out))

    def _snapshot(self) -> tuple[list[torch.Tensor], dict]:
        state = {id(p): {k: v.clone() for k, v in s.items() if torch.is_tensor(v)} for p, s in self.optim.state.items()}
        return [p.detach().clone() for p in self.params], state

    @torch.no_grad()
    def _restore(self, saved: tuple[list[torch.Tensor], dict]) -> None:
        """The weights as before the warm-up; the optimiser's state as before it, or zero where the warm-up
        created it (Adam's first step from a zero state equals its step from no state)."""
        params, state = saved
        for p, v in zip(self.params, params, strict=True):
            p.copy_(v)
        for p, s in self.optim.state.items():
            before = state.get(id(p), {})
            for k, v in s.items():
                if torch.is_tensor(v):
                    v.copy_(before[k]) if k in before else v.zero_()
