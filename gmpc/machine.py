"""The measuring-machine interface that part programs drive.

It is shaped after I++ DME (``GoTo``, ``PtMeas``, tool selection). The interpreter
talks only to :class:`Machine`; the simulated CMM (:mod:`gmpc.simulator`), the
:class:`DryRunMachine` below, or an adapter to a real CMM implement it.

Conventions
-----------
* Coordinates are machine coordinates, in the machine's `units`.
* ``approach`` is the unit direction of probe travel *into* the surface. The
  surface normal at a clean hit points the other way. (I++'s ``IJK`` is
  ``-approach``; AVAIL's ``MEASURE/`` vector is ``approach``.)
* A probe hit that touches nothing within ``search_distance`` past the nominal
  point raises :class:`~gmpc.errors.SurfaceNotFoundError` and records nothing.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from typing import Protocol, runtime_checkable

import numpy as np

from ._results import Result, result
from ._validation import as_vector, check_nonnegative, check_positive
from .errors import MachineError, SurfaceNotFoundError

__all__ = ["Hit", "ToolInfo", "Machine", "DryRunMachine", "probe_arguments"]


@result
class Hit(Result):
    """One probed point.

    Attributes
    ----------
    point : numpy.ndarray
        The reported point: the probe-compensated surface point, or the ball centre
        when compensation is off.
    normal : numpy.ndarray
        Unit surface normal at the contact, pointing out of the material.
    nominal : numpy.ndarray
        The commanded nominal point (for manual hits, the hit itself).
    approach : numpy.ndarray
        Unit direction of travel at contact.
    centre : numpy.ndarray
        Ball centre at the trigger.
    compensated : bool
        Whether `point` is compensated for the tip radius.
    feature : str or None
        What was touched, as ``"name.face"``, when the machine knows (the simulated
        CMM does; a real one does not).
    """

    point: np.ndarray
    normal: np.ndarray
    nominal: np.ndarray
    approach: np.ndarray
    centre: np.ndarray
    compensated: bool = True
    feature: str | None = None


@result
class ToolInfo(Result):
    """A probe tip: its name and effective radius (machine units)."""

    name: str
    radius: float


@runtime_checkable
class Machine(Protocol):
    """What a part program needs from a CMM."""

    units: str

    def move_to(self, point: Sequence[float]) -> None:
        """Move the probe (ball centre) to `point`."""

    def probe(self, nominal: Sequence[float], approach: Sequence[float],
              search_distance: float) -> Hit:
        """Probe the surface near `nominal`, travelling along `approach`."""

    def manual_hits(self, n: int, target: str) -> list[Hit]:
        """Take `n` operator hits on the feature the program calls `target`."""

    def select_tool(self, name: str) -> ToolInfo:
        """Make `name` the active tip and return it."""

    def position(self) -> np.ndarray:
        """The current ball-centre position."""


def probe_arguments(nominal: Sequence[float], approach: Sequence[float],
                    search_distance: float) -> tuple[np.ndarray, np.ndarray, float]:
    """Validate the arguments of :meth:`Machine.probe`.

    Returns the nominal point, the unit approach vector and the search distance.
    """
    p = as_vector(nominal, name="nominal", size=3)
    a = as_vector(approach, name="approach", size=3)
    norm = float(np.linalg.norm(a))
    if norm == 0.0:
        raise MachineError("approach must be a non-zero vector, got [0, 0, 0].")
    search = check_nonnegative(search_distance, name="search_distance")
    return p, a / norm, search


class DryRunMachine:
    """A machine that returns nominal hits instantly, for checks and benchmarks.

    Parameters
    ----------
    units : str
        ``"inch"`` or ``"mm"``.
    tip_radius : float
        The radius reported by :meth:`select_tool`.
    manual : mapping of str to (n, 3) array_like, optional
        Points to return for ``manual_hits(n, target)``, cycled as needed.
    """

    def __init__(self, *, units: str = "mm", tip_radius: float = 1.0,
                 manual: Mapping[str, Sequence[Sequence[float]]] | None = None) -> None:
        self.units = units
        self._tool = ToolInfo(name="dry-run", radius=check_positive(tip_radius,
                                                                    name="tip_radius"))
        self._pos = np.zeros(3)
        self._manual = {k.upper(): np.asarray(v, dtype=float) for k, v in
                        (manual or {}).items()}

    def move_to(self, point: Sequence[float]) -> None:
        """Move instantly."""
        self._pos = as_vector(point, name="point", size=3)

    def probe(self, nominal: Sequence[float], approach: Sequence[float],
              search_distance: float) -> Hit:
        """Return the nominal point as the hit."""
        p, a, _ = probe_arguments(nominal, approach, search_distance)
        centre = p - self._tool.radius * a
        self._pos = centre
        return Hit(point=p, normal=-a, nominal=p, approach=a, centre=centre)

    def manual_hits(self, n: int, target: str) -> list[Hit]:
        """Return the configured points for `target`."""
        pts = self._manual.get(target.upper())
        if pts is None or len(pts) == 0:
            raise SurfaceNotFoundError(
                f"the dry-run machine has no manual hit positions for {target!r}."
            )
        out = []
        for i in range(n):
            p = pts[i % len(pts)]
            out.append(Hit(point=p, normal=np.array([0.0, 0.0, 1.0]), nominal=p,
                           approach=np.array([0.0, 0.0, -1.0]), centre=p))
        return out

    def select_tool(self, name: str) -> ToolInfo:
        """Return the single dry-run tip."""
        return self._tool

    def position(self) -> np.ndarray:
        """The last commanded position."""
        return self._pos.copy()
