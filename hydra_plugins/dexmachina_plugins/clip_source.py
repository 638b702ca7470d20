"""Serve the Hydra group `clip` from clip strings, so `clip=ketchup-0-100` works for any valid string.

A clip is `<obj>-<start>-<end>[-sXX][-uYY]`; there is no file per clip. Files under `conf/clip/`, if a
user adds some, still take precedence because the file source comes first in the search path.
"""

from hydra.core.config_search_path import ConfigSearchPath
from hydra.core.object_type import ObjectType
from hydra.plugins.config_source import ConfigLoadError, ConfigResult, ConfigSource
from hydra.plugins.search_path_plugin import SearchPathPlugin
from omegaconf import OmegaConf

from src.data.clips import SUGGESTED_CLIPS, parse_clip

GROUP = "clip"


def _clip_name(config_path: str) -> str | None:
    path = config_path[:-5] if config_path.endswith(".yaml") else config_path
    group, _, name = path.partition("/")
    return name if group == GROUP and name else None


class ClipConfigSource(ConfigSource):
    @staticmethod
    def scheme() -> str:
        return "dexclip"

    def load_config(self, config_path: str) -> ConfigResult:
        name = _clip_name(config_path)
        try:
            clip = parse_clip(name or "")
        except ValueError as e:
            raise ConfigLoadError(str(e)) from None
        return ConfigResult(
            config=OmegaConf.create(clip.to_dict()),
            path=f"{self.scheme()}://{self.path}",
            provider=self.provider,
            header={"package": None},
        )

    def available(self) -> bool:
        return True

    def is_group(self, config_path: str) -> bool:
        return config_path in ("", GROUP)

    def is_config(self, config_path: str) -> bool:
        name = _clip_name(config_path)
        if name is None:
            return False
        try:
            parse_clip(name)
        except ValueError:
            return False
        return True

    def list(self, config_path: str, results_filter: ObjectType | None) -> list[str]:
        if config_path == "" and results_filter in (None, ObjectType.GROUP):
            return [GROUP]
        if config_path == GROUP and results_filter in (None, ObjectType.CONFIG):
            return sorted(SUGGESTED_CLIPS)
        return []


class ClipSearchPath(SearchPathPlugin):
    def manipulate_search_path(self, search_path: ConfigSearchPath) -> None:
        search_path.append(provider="dexmachina-clips", path="dexclip://clips")
