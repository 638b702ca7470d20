"""The `contact` config node as typed settings (conf/config.yaml holds the values)."""

from __future__ import annotations

from dataclasses import dataclass


@dataclass(frozen=True)
class ContactSettings:
    """`contact` (conf/config.yaml holds the values)."""

    gamma: float  # m, an object surface point this close to the hand surface is in contact
    max_points: int  # N_c, contact points kept per frame and hand
