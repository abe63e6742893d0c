# Type stubs of the rodgas package. The keyword arguments are those of
# rodgas.parameters() (the library's parameter table); python/tests/
# test_package.py checks that these stubs list exactly them.
import os
from typing import Any, Callable, Dict, List, Optional, Sequence, Union

import numpy as np
import numpy.typing as npt

__version__: str

Progress = Union[bool, None, Callable[[int, int], Any]]
FloatArray = npt.NDArray[np.float64]
Observers = Union[str, Sequence[str], None]
PathLike = Union[str, "os.PathLike[str]"]

def parameters() -> List[Dict[str, Any]]: ...
def point_seed(seed: int, k: int) -> int: ...

class Observable:
    mean: float
    stderr: float
    unit: str
    meaning: str
    def __init__(self, mean: float, stderr: float, unit: str, meaning: str = "") -> None: ...

class Result:
    summary: Dict[str, Any]
    params: Dict[str, Any]
    derived: Dict[str, Any]
    controls: Dict[str, Any]
    observers: Dict[str, Any]
    run: Dict[str, Any]
    counters: Dict[str, Any]
    observables: Dict[str, Observable]
    tables: Dict[str, Dict[str, FloatArray]]
    units: Dict[str, Dict[str, str]]
    @property
    def complete(self) -> bool: ...
    def save(self, dir: PathLike) -> PathLike: ...
    def __eq__(self, other: object) -> bool: ...

def run(
    *,
    n: int = 40,
    length: float = 40.0,
    density: Optional[float] = None,
    sigma: float = 0.2,
    mass: float = 1.0,
    restitution: float = 0.6,
    gamma: float = 0.2,
    bath_temperature: float = 1.0,
    bath: str = "kramers",
    andersen_rate: float = 1.0,
    no_collisions: bool = False,
    dt: Optional[float] = None,
    warmup: float = 500.0,
    time: float = 5000.0,
    seed: int = 1,
    blocks: int = 32,
    guard_tc: Optional[float] = None,
    max_events_per_step: int = 50000000,
    observers: Observers = "all",
    no_observers: bool = False,
    progress: Progress = False,
) -> Result: ...

def sweep(
    *,
    threads: Optional[int] = None,
    n: Union[int, Sequence[int]] = 40,
    length: Union[float, Sequence[float]] = 40.0,
    density: Union[None, float, Sequence[float]] = None,
    sigma: Union[float, Sequence[float]] = 0.2,
    mass: Union[float, Sequence[float]] = 1.0,
    restitution: Union[float, Sequence[float]] = 0.6,
    gamma: Union[float, Sequence[float]] = 0.2,
    bath_temperature: Union[float, Sequence[float]] = 1.0,
    bath: str = "kramers",
    andersen_rate: Union[float, Sequence[float]] = 1.0,
    no_collisions: bool = False,
    dt: Union[None, float, Sequence[float]] = None,
    warmup: float = 500.0,
    time: float = 5000.0,
    seed: int = 1,
    blocks: int = 32,
    guard_tc: Optional[float] = None,
    max_events_per_step: int = 50000000,
    observers: Observers = "none",
    no_observers: bool = False,
    progress: Progress = False,
) -> List[Result]: ...

def sweep_table(results: Sequence[Result], swept: Optional[str] = None) -> Dict[str, np.ndarray]: ...
def load(dir: PathLike) -> Result: ...

def theory(
    *,
    n: int = 40,
    length: float = 40.0,
    density: Optional[float] = None,
    sigma: float = 0.2,
    mass: float = 1.0,
    restitution: float = 0.6,
    gamma: float = 0.2,
    bath_temperature: float = 1.0,
    bath: str = "kramers",
    andersen_rate: float = 1.0,
    no_collisions: bool = False,
) -> Dict[str, Dict[str, Any]]: ...

def curve(
    name: str,
    x: npt.ArrayLike,
    *,
    n: int = 40,
    length: float = 40.0,
    density: Optional[float] = None,
    sigma: float = 0.2,
    mass: float = 1.0,
    restitution: float = 0.6,
    gamma: float = 0.2,
    bath_temperature: float = 1.0,
    bath: str = "kramers",
    andersen_rate: float = 1.0,
    no_collisions: bool = False,
) -> FloatArray: ...

class Simulation:
    def __init__(
        self,
        *,
        n: int = 40,
        length: float = 40.0,
        density: Optional[float] = None,
        sigma: float = 0.2,
        mass: float = 1.0,
        restitution: float = 0.6,
        gamma: float = 0.2,
        bath_temperature: float = 1.0,
        bath: str = "kramers",
        andersen_rate: float = 1.0,
        no_collisions: bool = False,
        dt: Optional[float] = None,
        seed: int = 1,
        guard_tc: Optional[float] = None,
        max_events_per_step: int = 50000000,
    ) -> None: ...
    def step(self, k: int = 1, progress: Progress = False) -> None: ...
    def advance(self, time: float, progress: Progress = False) -> int: ...
    @property
    def positions(self) -> FloatArray: ...
    @property
    def wrapped_positions(self) -> FloatArray: ...
    @property
    def velocities(self) -> FloatArray: ...
    @property
    def time(self) -> float: ...
    @property
    def dt(self) -> float: ...
    @property
    def n(self) -> int: ...
    @property
    def counters(self) -> Dict[str, int]: ...
    @property
    def params(self) -> Dict[str, Any]: ...
