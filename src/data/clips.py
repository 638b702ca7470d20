"""Clip strings: `<obj>-<start>-<end>[-sXX][-uYY]`, e.g. `ketchup-0-100` or `lidbox-0-300-s01-u01`.

The same string selects an ARCTIC sequence slice or one of the project's synthetic demonstrations.
Subject and use default to s01 and u01, as in DexMachina.
"""

from __future__ import annotations

import re
from dataclasses import dataclass

CLIP_RE = re.compile(
    r"^(?P<obj>[a-z][a-z0-9_]*)-(?P<start>\d+)-(?P<end>\d+)(?:-(?P<subject>s\d{2}))?(?:-(?P<use>u\d{2}))?$"
)
CLIP_FORM = "<obj>-<start>-<end>[-sXX][-uYY], e.g. ketchup-0-100 or lidbox-0-300-s01-u01"

# Synthetic demonstrations shipped with the project (src/data/synthetic): object -> frames available.
SYNTHETIC_OBJECTS = ("lidbox", "booklet", "clamshell")
# Offered by `--help` and tab completion; any valid string works.
SUGGESTED_CLIPS = ("lidbox-0-100", "lidbox-0-300", "booklet-0-100", "booklet-0-300", "clamshell-0-300")


@dataclass(frozen=True)
class Clip:
    obj: str
    start: int
    end: int
    subject: str = "s01"
    use: str = "u01"

    @property
    def name(self) -> str:
        return f"{self.obj}-{self.start}-{self.end}"

    @property
    def full_name(self) -> str:
        return f"{self.obj}-{self.start}-{self.end}-{self.subject}-{self.use}"

    @property
    def num_frames(self) -> int:
        return self.end - self.start

    @property
    def sequence(self) -> str:
        """ARCTIC sequence name, e.g. `ketchup_use_01`."""
        return f"{self.obj}_use_{self.use[1:]}"

    def to_dict(self) -> dict:
        return {
            "name": self.name,
            "obj": self.obj,
            "start": self.start,
            "end": self.end,
            "subject": self.subject,
            "use": self.use,
        }


def parse_clip(text: str) -> Clip:
    """Parse a clip string; raise ValueError naming the expected form."""
    m = CLIP_RE.match(text.strip())
    if not m:
        raise ValueError(f"clip '{text}' is not of the form {CLIP_FORM}")
    start, end = int(m["start"]), int(m["end"])
    if end <= start:
        raise ValueError(f"clip '{text}': end frame {end} must be greater than start frame {start}")
    return Clip(m["obj"], start, end, m["subject"] or "s01", m["use"] or "u01")
