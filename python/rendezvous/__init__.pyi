# Type hints for editors and help() (the .pyi file of the rendezvous package; docs/python.md).
# tests/python/test_install.py checks that it declares every public name with the module's parameter names.
import os
from typing import Any, Callable, Dict, Iterable, KeysView, List, Optional, Sequence, Union

import numpy as np
import numpy.typing as npt

__version__: str
ENGINES: tuple[str, str, str]
LAWS: tuple[str, ...]

PathLike = Union[str, os.PathLike[str]]
ScenarioLike = Union["Scenario", PathLike, Dict[str, Any]]
Progress = Union[None, bool, Callable[[float, float], object]]

class InvalidArgument(ValueError): ...
class ScenarioError(InvalidArgument): ...
class SweepError(InvalidArgument): ...
class OutputError(OSError): ...
class ShardFailed(RuntimeError):
    shard: int
    count: int

class Observation:
    robot: int
    x: npt.NDArray[np.float64]
    q: npt.NDArray[np.float64]
    qd: npt.NDArray[np.float64]
    theta_hat: npt.NDArray[np.float64]
    neighbours: List[tuple[float, npt.NDArray[np.float64], npt.NDArray[np.float64]]]
    qd_r: npt.NDArray[np.float64]
    qdd_r: npt.NDArray[np.float64]
    s: npt.NDArray[np.float64]
    active_bearings: int
    @property
    def num_dofs(self) -> int: ...
    @property
    def num_params(self) -> int: ...
    @property
    def param_names(self) -> List[str]: ...
    def regressor(self, acc: npt.ArrayLike, vel: npt.ArrayLike) -> npt.NDArray[np.float64]: ...

Law = Callable[[Observation], tuple[npt.ArrayLike, npt.ArrayLike]]

class Scenario:
    @classmethod
    def from_yaml(cls, path: PathLike, overrides: Iterable[str] = ...) -> Scenario: ...
    @classmethod
    def from_text(cls, text: str, overrides: Iterable[str] = ..., origin: str = ...) -> Scenario: ...
    @classmethod
    def from_dict(cls, d: Dict[str, Any], overrides: Iterable[str] = ...,
                  origin: str = ...) -> Scenario: ...
    def with_overrides(self, *overrides: str) -> Scenario: ...
    def with_seed(self, seed: int) -> Scenario: ...
    def to_yaml(self, path: Optional[PathLike] = ...) -> str: ...
    @property
    def name(self) -> str: ...
    @property
    def description(self) -> str: ...
    @property
    def seed(self) -> int: ...
    @property
    def robot_names(self) -> List[str]: ...
    @property
    def model_names(self) -> List[str]: ...
    @property
    def num_robots(self) -> int: ...
    @property
    def num_dofs(self) -> int: ...
    @property
    def duration(self) -> float: ...
    @property
    def delta(self) -> float: ...

def as_scenario(scenario: ScenarioLike) -> Scenario: ...

class Result:
    scenario: Scenario
    engine: str
    engine_note: str
    laws: List[str]
    summary: Dict[str, Any]
    t: npt.NDArray[np.float64]               # (T,)
    total_distance: npt.NDArray[np.float64]  # (T,)
    rendezvous_flag: npt.NDArray[np.bool_]   # (T,)
    active_edges: npt.NDArray[np.int32]      # (T,)
    spread: npt.NDArray[np.float64]          # (T,)
    V: npt.NDArray[np.float64]               # (T,)
    V_distance: npt.NDArray[np.float64]      # (T,)
    V_kinetic: npt.NDArray[np.float64]       # (T,)
    V_estimation: npt.NDArray[np.float64]    # (T,)
    V_dot: npt.NDArray[np.float64]           # (T,)
    min_clearance: npt.NDArray[np.float64]   # (T,) smallest gap between two bodies; NaN with one robot
    q: npt.NDArray[np.float64]               # (T, N, d)
    qd: npt.NDArray[np.float64]              # (T, N, d)
    tau: npt.NDArray[np.float64]             # (T, N, d)
    u: npt.NDArray[np.float64]               # (T, N, U)
    theta_hat: npt.NDArray[np.float64]       # (T, N, P)
    theta: npt.NDArray[np.float64]           # (N, P)
    x: npt.NDArray[np.float64]               # (T, N, S)
    speed: npt.NDArray[np.float64]           # (T, N)
    heading: npt.NDArray[np.float64]         # (T, N)
    v: npt.NDArray[np.float64]               # (T, N)
    omega: npt.NDArray[np.float64]           # (T, N)
    @property
    def status(self) -> str: ...
    @property
    def robot_names(self) -> List[str]: ...
    def save(self, directory: PathLike, timing: bool = ...) -> str: ...
    def report(self, directory: PathLike, animation: bool = ...) -> str: ...
    def plot(self, names: Optional[Sequence[str]] = ...) -> Dict[str, Any]: ...
    def to_pandas(self, table: str = ...) -> Any: ...

class Table:
    columns: Dict[str, np.ndarray]
    def __getitem__(self, key: str) -> np.ndarray: ...
    def __contains__(self, key: str) -> bool: ...
    def __len__(self) -> int: ...
    def keys(self) -> KeysView[str]: ...
    def to_pandas(self) -> Any: ...

def run(scenario: ScenarioLike, engine: str = ..., threads: int = ..., record: bool = ...,
        progress: Progress = ...,
        law: Union[None, str, Law, Sequence[Optional[Law]], Dict[str, Law]] = ...) -> Result: ...
def run_batch(scenarios: Iterable[ScenarioLike], engine: str = ..., threads: Optional[int] = ...,
              progress: Progress = ..., chunk: int = ...) -> Table: ...
def sweep(source: Union[PathLike, Dict[str, Any]], overrides: Iterable[str] = ...,
          out_dir: Optional[PathLike] = ..., threads: Optional[int] = ..., progress: Progress = ...,
          resume: bool = ..., max_runs: int = ..., reference_only: bool = ...,
          executor: Any = ..., shards: Optional[int] = ...) -> Table: ...
