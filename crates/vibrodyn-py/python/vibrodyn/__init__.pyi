from typing import Any, Callable, Dict, Mapping, Optional, Sequence

__version__: str
COMMIT: str

Law = Callable[[float, float], float]
Progress = Callable[[int, int], Any]

class VibrodynError(Exception): ...
class DescriptionError(VibrodynError): ...
class BuildError(VibrodynError): ...
class SimulationError(VibrodynError): ...
class ArgumentError(VibrodynError): ...

class Result(dict):
    metadata: Dict[str, Any]
    def __init__(self, data: Mapping[str, Any], metadata: Mapping[str, Any]) -> None: ...

class Machine:
    @property
    def name(self) -> str: ...
    @property
    def origin(self) -> str: ...
    @property
    def parameters(self) -> Dict[str, float]: ...
    @property
    def fingerprint(self) -> str: ...
    def set(self, path: str, value: Any) -> "Machine": ...
    def get(self, path: str) -> Any: ...
    def to_toml(self) -> str: ...
    def copy(self) -> "Machine": ...
    def harmonic(self, omega: Sequence[float]) -> Result: ...
    def modes(self) -> Result: ...
    def steady_state(
        self,
        *,
        synchronous_speed: Optional[float] = ...,
        feed_mass: Optional[float] = ...,
        K: Optional[float] = ...,
        eccentricity: Optional[float] = ...,
        scheme: Optional[str] = ...,
        max_time: float = ...,
        min_time: float = ...,
        tolerance: float = ...,
        window_periods: int = ...,
        sample_every: int = ...,
        max_wall_time: Optional[float] = ...,
        progress: Optional[Progress] = ...,
        K_linear: bool = ...,
        plain_settling: bool = ...,
    ) -> Result: ...
    def run(
        self,
        t_end: float,
        *,
        history_every: int = ...,
        scheme: Optional[str] = ...,
        synchronous_speed: Optional[float] = ...,
        feed_mass: Optional[float] = ...,
        K: Optional[float] = ...,
        eccentricity: Optional[float] = ...,
        progress: Optional[Progress] = ...,
    ) -> Result: ...
    def sweep(
        self,
        *,
        omega: Sequence[float],
        K: Optional[Sequence[float]] = ...,
        feed_mass: Optional[Sequence[float]] = ...,
        eccentricity: Optional[Sequence[float]] = ...,
        vary: Optional[Mapping[str, Sequence[float]]] = ...,
        scheme: Optional[str] = ...,
        max_time: float = ...,
        min_time: float = ...,
        tolerance: float = ...,
        window_periods: int = ...,
        sample_every: int = ...,
        threads: Optional[int] = ...,
        progress: Optional[Progress] = ...,
    ) -> Result: ...
    def tune(
        self,
        *,
        bracket: tuple[float, float] = ...,
        K: Optional[float] = ...,
        feed_mass: Optional[float] = ...,
        eccentricity: Optional[float] = ...,
        omega_tolerance: float = ...,
        scheme: Optional[str] = ...,
        max_time: float = ...,
        min_time: float = ...,
        tolerance: float = ...,
        progress: Optional[Progress] = ...,
    ) -> Result: ...

def load(path: str, set: Optional[Mapping[str, Any]] = ..., laws: Optional[Mapping[str, Law]] = ...) -> Machine: ...
def loads(text: str, origin: str = ..., set: Optional[Mapping[str, Any]] = ..., laws: Optional[Mapping[str, Law]] = ...) -> Machine: ...
