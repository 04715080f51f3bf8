"""vibrodyn from Python: machine descriptions loaded, varied and analysed, results as numpy arrays.

    >>> import vibrodyn, numpy as np
    >>> m = vibrodyn.load("examples/fig5/feeder_no_feed.toml")
    >>> r = m.harmonic(np.arange(100, 110, 0.01))
    >>> r["omega_rad_s"][np.argmin(r["foundation_force_N"])]   # the frame's anti-resonance

Every result is a :class:`Result`: a dict of numpy arrays keyed by the command line's CSV column
names (``pandas.DataFrame(result)`` just works), or of values for one steady state, with the
run's provenance in ``result.metadata`` (vibrodyn version, git commit, description hash, call).
Errors raise :class:`VibrodynError` subclasses with the command line's messages, which name the
key or the argument. Long computations release the GIL, stop on Ctrl-C (``KeyboardInterrupt``)
and report progress to an optional ``progress(done, total)`` callback. See docs/python.md.
"""

from __future__ import annotations

from typing import Any, Callable, Dict, Mapping, Optional, Sequence

from . import _vibrodyn
from ._vibrodyn import (
    ArgumentError,
    BuildError,
    COMMIT,
    DescriptionError,
    SimulationError,
    VibrodynError,
    __version__,
)

__all__ = [
    "load",
    "loads",
    "Machine",
    "Result",
    "VibrodynError",
    "DescriptionError",
    "BuildError",
    "SimulationError",
    "ArgumentError",
    "__version__",
    "COMMIT",
]

Law = Callable[[float, float], float]
Progress = Callable[[int, int], Any]


class Result(dict):
    """A result: a dict (of numpy arrays, or of values) with its provenance in ``metadata``."""

    def __init__(self, data: Mapping[str, Any], metadata: Mapping[str, Any]):
        super().__init__(data)
        self.metadata: Dict[str, Any] = dict(metadata)


def _result(pair) -> Result:
    data, meta = pair
    return Result(data, meta)


class Machine:
    """A machine description as written (its ``extends``, variant and settings applied).

    Made by :func:`load` or :func:`loads`. :meth:`set` changes a value by its path
    (``body.trough.mass_kg``, ``parameters.beta_deg``); every analysis resolves the description
    as it then is.
    """

    def __init__(self, inner: "_vibrodyn.Machine"):
        self._inner = inner

    @property
    def name(self) -> str:
        """The machine's name."""
        return self._inner.name

    @property
    def origin(self) -> str:
        """Where the description came from."""
        return self._inner.origin

    @property
    def parameters(self) -> Dict[str, float]:
        """The evaluated ``[parameters]``."""
        return self._inner.parameters

    @property
    def fingerprint(self) -> str:
        """FNV-1a 64 of the description as written (after ``extends``, its variant, settings)."""
        return self._inner.fingerprint

    def set(self, path: str, value: Any) -> "Machine":
        """Sets ``path`` (``KIND.NAME.KEY``, ``machine.KEY``, ``parameters.NAME``) to ``value``
        (a number, a string, ``"= expression"``, a list or a dict); returns the machine."""
        self._inner.set(path, value)
        return self

    def get(self, path: str) -> Any:
        """The value at ``path`` as written (an expression as its text), or None."""
        return self._inner.get(path)

    def to_toml(self) -> str:
        """The description as written, as TOML text."""
        return self._inner.to_toml()

    def copy(self) -> "Machine":
        """A copy: settings made on it do not change this machine."""
        return Machine(self._inner.copy())

    def harmonic(self, omega: Sequence[float]) -> Result:
        """The linear frequency response at the frequencies ``omega`` (rad/s): the columns of
        ``vibrodyn harmonic`` (``omega_rad_s``, ``foundation_force_N``, amplitudes, phases)."""
        return _result(self._inner.harmonic(list(map(float, omega))))

    def modes(self) -> Result:
        """Natural frequencies (``frequency_rad_s``), damping ratios and mode shapes, as
        ``vibrodyn modes``."""
        return _result(self._inner.modes())

    def steady_state(self, *, progress: Optional[Progress] = None, **options: Any) -> Result:
        """One steady state in the time domain, as ``vibrodyn run`` (its JSON's
        ``steady_state``): ``synchronous_speed``, ``feed_mass``, ``K``, ``eccentricity``,
        ``scheme``, ``max_time``, ``min_time``, ``tolerance``, ``window_periods``,
        ``sample_every``, ``max_wall_time``; ``progress(t_ms, max_ms)``. Without ``scheme``,
        the scheme advised for the machine's feeds, as the command line."""
        return _result(self._inner.steady_state(progress=progress, **options))

    def run(
        self,
        t_end: float,
        *,
        history_every: int = 10,
        progress: Optional[Progress] = None,
        **options: Any,
    ) -> Result:
        """A time run of ``t_end`` s from the linear start (at rest without an excitation),
        every ``history_every``-th step recorded: the columns of ``vibrodyn run --history``
        (``t_s``, coordinates, velocities, element quantities, foundation force, feed)."""
        return _result(
            self._inner.run(t_end, history_every=history_every, progress=progress, **options)
        )

    def sweep(
        self,
        *,
        omega: Sequence[float],
        vary: Optional[Mapping[str, Sequence[float]]] = None,
        progress: Optional[Progress] = None,
        **options: Any,
    ) -> Result:
        """Steady states over a grid, as ``vibrodyn sweep`` (the same columns and numbers):
        ``omega`` the supply speeds, ``K``, ``feed_mass``, ``eccentricity`` lists, ``vary`` a
        dict of path to values, ``threads``, and the options of :meth:`steady_state`."""
        vary_lists = None if vary is None else {k: list(map(float, v)) for k, v in vary.items()}
        return _result(
            self._inner.sweep(
                omega=list(map(float, omega)), vary=vary_lists, progress=progress, **options
            )
        )

    def tune(self, *, progress: Optional[Progress] = None, **options: Any) -> Result:
        """The supply speed of the smallest foundation force, as ``vibrodyn tune``:
        ``bracket=(low, high)``, ``K``, ``feed_mass``, ``eccentricity``, ``omega_tolerance``."""
        return _result(self._inner.tune(progress=progress, **options))

    def __repr__(self) -> str:
        return repr(self._inner)


def load(
    path: str,
    set: Optional[Mapping[str, Any]] = None,
    laws: Optional[Mapping[str, Law]] = None,
) -> Machine:
    """Reads a description file (following ``extends``). ``set`` maps paths to values applied in
    order; ``laws`` names the Python functions ``law(elongation_m, rate_m_s) -> tension_N`` its
    ``python_spring`` elements use (the slow path, for prototyping a law)."""
    return Machine(_vibrodyn.load(str(path), set=dict(set) if set else None, laws=dict(laws) if laws else None))


def loads(
    text: str,
    origin: str = "<string>",
    set: Optional[Mapping[str, Any]] = None,
    laws: Optional[Mapping[str, Law]] = None,
) -> Machine:
    """Reads a description from TOML text (it cannot ``extends``); ``origin`` labels errors."""
    return Machine(
        _vibrodyn.loads(text, origin=origin, set=dict(set) if set else None, laws=dict(laws) if laws else None)
    )
