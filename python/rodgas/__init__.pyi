# Type stubs of the rodgas package (the keyword arguments are those of
# rodgas.parameters(); python/tests/test_package.py checks they match).
from typing import Any, Callable, Dict, List, Optional, Union

import numpy as np
import numpy.typing as npt

__version__: str

Progress = Union[bool, None, Callable[[int, int], Any]]
FloatArray = npt.NDArray[np.float64]

def parameters() -> List[Dict[str, Any]]: ...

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
