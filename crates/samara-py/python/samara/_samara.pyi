"""Type stubs of the compiled core (``samara._samara``)."""

from os import PathLike
from typing import Any, Dict, List, Mapping, Optional, Sequence, Tuple, Union

import numpy as np
import numpy.typing as npt

__version__: str

class ConfigError(ValueError):
    """A configuration or request samara cannot use; the message names the key path."""

class SamaraError(RuntimeError):
    """A computation that failed (no convergence, a singular system)."""

class Config:
    """A preset, optionally a TOML document (file, text or dict), then overrides."""

    def __init__(
        self,
        preset: Optional[str] = None,
        *,
        file: Union[str, PathLike, None] = None,
        toml: Optional[str] = None,
        values: Optional[Mapping[str, Any]] = None,
    ) -> None: ...
    def set(self, key: str, value: Any) -> "Config":
        """Sets one key path, as ``--set KEY=VALUE``; raises ConfigError naming it."""
    def update(self, values: Mapping[str, Any]) -> "Config":
        """Sets several key paths, checked together."""
    def get(self, key: str) -> Any:
        """The value at a key path; KeyError when unset."""
    def copy(self) -> "Config": ...
    def to_toml(self) -> str:
        """The fully resolved configuration as TOML (``samara config``)."""
    def to_dict(self) -> Dict[str, Any]: ...
    @property
    def preset(self) -> str: ...
    @property
    def name(self) -> str: ...
    def __eq__(self, other: object) -> bool: ...

def inertia(cfg: Config) -> Dict[str, Any]: ...
def run(cfg: Config) -> Dict[str, Any]: ...
def steady(cfg: Config, guess_time: float = 30.0) -> Dict[str, Any]: ...
def continuation(
    cfg: Config, key: str, start: float, stop: float, max_points: int = 2000, max_step: float = 0.05
) -> Dict[str, Any]: ...
def plan(cfg: Config, kind: str, spec: Dict[str, Any]) -> Tuple[int, List[str]]: ...
def rows(
    cfg: Config,
    kind: str,
    spec: Dict[str, Any],
    indices: Optional[Sequence[int]] = None,
    jobs: Optional[int] = None,
) -> List[List[str]]: ...
def table(header: Sequence[str], rows: Sequence[Sequence[str]]) -> List[Union[npt.NDArray[Any], List[Any]]]: ...
def execute(
    cfg: Config,
    kind: str,
    spec: Dict[str, Any],
    jobs: Optional[int] = None,
    out: Union[str, PathLike, None] = None,
) -> Dict[str, Any]: ...
def dispersal_summary(
    cfg: Config, spec: Dict[str, Any], header: Sequence[str], rows: Sequence[Sequence[str]]
) -> Dict[str, Any]: ...
def optimize(
    cfg: Config,
    vary: Sequence[Tuple[str, float, float]],
    objective: str = "w_d",
    constraints: Sequence[str] = (),
    margin: float = 1e-3,
    scan: int = 0,
    max_iters: int = 200,
) -> Dict[str, Any]: ...
def fit(
    cfg: Config,
    free: Sequence[str],
    measured: Optional[str] = None,
    data: Optional[Sequence[Tuple[str, float, float]]] = None,
) -> Dict[str, Any]: ...
