"""Reading run and design files: typed, located access to a parsed TOML table.

Every value a user can get wrong is read through :class:`Table`, which knows the file
and the dotted key, so that each bad value becomes one :class:`~gmpc.errors.ConfigError`
naming the file, the key, what was found and what was expected. A table must be
:meth:`Table.close`-d after reading: any key left over is an unknown key.

Any real number may be written as a distribution, ``{ value = 20.0, sigma = 0.5 }``
(normal) or ``{ value = 20.0, half_width = 1.0 }`` (uniform), and is then drawn afresh
each time the setup is built with a new seed. That is how Monte Carlo runs resample the
uncertain parameters of a task.
"""

from __future__ import annotations

import difflib
import math
import numbers
import tomllib
from collections.abc import Iterable, Sequence
from pathlib import Path
from typing import Any

import numpy as np

from .errors import ConfigError

__all__ = ["Table", "MISSING", "ordinal"]


# gmpc's two kinds of TOML file, each told by the key only it has, so that a file given
# to the wrong command gets pointed at the right one instead of failing on its first key.
_KINDS = {
    "design": ("inspect", "a plan-inspection design file", "gmpc plan-inspection",
               "docs/design-file.md"),
    "gdt": ("callouts", "a GD&T callout file", "gmpc gdt", "docs/gdt.md"),
}


def load_toml(path: Path, *, kind: str | None = None) -> dict:
    """Parse a TOML file, turning every failure into a ConfigError that names it.

    With `kind` (``"design"`` or ``"gdt"``), a file of the other kind is refused with a
    message that names the command it is for.
    """
    try:
        data = tomllib.loads(path.read_text(encoding="utf-8"))
    except tomllib.TOMLDecodeError as exc:
        raise ConfigError(f"is not valid TOML ({exc}).", path=str(path)) from None
    except UnicodeDecodeError:
        raise ConfigError("is not UTF-8 text.", path=str(path)) from None
    if kind is not None and _KINDS[kind][0] not in data:
        for other, (key, what, command, doc) in _KINDS.items():
            if other != kind and key in data:
                raise ConfigError(
                    f"is {what} (it has [[{key}]]), not {_KINDS[kind][1]}: run "
                    f"`{command} {path}` instead (see {doc}).", path=str(path))
    return data


class _Missing:
    def __repr__(self) -> str:
        return "MISSING"


MISSING: Any = _Missing()


def ordinal(i: int) -> str:
    """'1st', '2nd', ... for messages."""
    suffix = "th" if 10 <= i % 100 <= 20 else {1: "st", 2: "nd", 3: "rd"}.get(i % 10, "th")
    return f"{i}{suffix}"


def _show(value: Any) -> str:
    text = repr(value)
    return text if len(text) <= 60 else text[:57] + "..."


class Table:
    """A TOML table being read, with its file and dotted key for messages.

    Parameters
    ----------
    data : dict
        The parsed table.
    path : str or None
        The file, for messages.
    key : str
        The dotted key of this table (``""`` for the top level).
    rng : numpy.random.Generator
        Draws values written as distributions, and ``"random"`` angles.
    """

    def __init__(self, data: Any, *, path: str | None, key: str,
                 rng: np.random.Generator) -> None:
        self.path = path
        self.key = key
        self.rng = rng
        if not isinstance(data, dict):
            raise self.error(f"must be a table, got {_show(data)}.", key=key or None)
        self._data = data
        self._seen: set[str] = set()
        self._asked: set[str] = set()

    # -- messages --------------------------------------------------------------
    def where(self, name: str) -> str:
        """The dotted key of `name` in this table."""
        return f"{self.key}.{name}" if self.key else name

    def error(self, message: str, *, key: str | None = None) -> ConfigError:
        """A ConfigError located at `key` (a full dotted key) in this file."""
        return ConfigError(message, path=self.path, key=key)

    def fail(self, name: str, message: str) -> ConfigError:
        """A ConfigError about the key `name` of this table."""
        return self.error(message, key=self.where(name))

    # -- access ----------------------------------------------------------------
    def has(self, name: str) -> bool:
        """Whether `name` is present (it is not marked as read)."""
        return name in self._data

    def raw(self, name: str, default: Any = MISSING) -> Any:
        """The raw value of `name`, marking it read; raise if required and absent."""
        self._asked.add(name)
        if name in self._data:
            self._seen.add(name)
            return self._data[name]
        if default is MISSING:
            raise self.fail(name, "is required but missing.")
        return default

    def close(self) -> None:
        """Raise on the first key that was never read."""
        for name in self._data:
            if name not in self._seen:
                valid = sorted(self._asked | set(getattr(self, "_allowed", ())))
                near = difflib.get_close_matches(name, valid, n=1)
                hint = f"; did you mean {near[0]!r}?" if near else ""
                listed = ", ".join(repr(v) for v in valid) or "none"
                raise self.fail(name, f"is not a known key here{hint} (known keys: {listed}).")

    def allow(self, names: Iterable[str]) -> None:
        """Declare optional keys that were not read, so the unknown-key hint lists them."""
        self._allowed = set(getattr(self, "_allowed", ())) | set(names)

    def table(self, name: str, *, default: Any = MISSING) -> Table | None:
        """A sub-table (``None`` when absent and `default` is ``None``)."""
        value = self.raw(name, default)
        if value is None:
            return None
        if not isinstance(value, dict):
            raise self.fail(name, f"must be a table, got {_show(value)}.")
        return Table(value, path=self.path, key=self.where(name), rng=self.rng)

    def tables(self, name: str) -> list[Table]:
        """An array of tables (empty when absent)."""
        value = self.raw(name, [])
        if isinstance(value, dict):
            value = [value]
        if not isinstance(value, list):
            raise self.fail(name, f"must be an array of tables, got {_show(value)}.")
        out = []
        for i, item in enumerate(value):
            key = f"{self.where(name)}[{i}]"
            if not isinstance(item, dict):
                raise self.error(f"must be a table, got {_show(item)}.", key=key)
            out.append(Table(item, path=self.path, key=key, rng=self.rng))
        return out

    def items(self) -> list[tuple[str, Any]]:
        """All (key, value) pairs, marking them read."""
        self._seen.update(self._data)
        return list(self._data.items())

    # -- typed readers ---------------------------------------------------------
    def string(self, name: str, *, default: Any = MISSING) -> str:
        """A string."""
        value = self.raw(name, default)
        if not isinstance(value, str):
            raise self.fail(name, f"must be a string, got {_show(value)}.")
        return value

    def choice(self, name: str, choices: Sequence[str], *, default: Any = MISSING) -> str:
        """One of `choices` (case and hyphen/underscore insensitive)."""
        value = self.raw(name, default)
        if isinstance(value, str):
            canon = value.strip().lower().replace("-", "_")
            for c in choices:
                if canon == c.replace("-", "_"):
                    return c
        listed = ", ".join(repr(c) for c in choices)
        raise self.fail(name, f"must be one of {listed}, got {_show(value)}.")

    def boolean(self, name: str, *, default: Any = MISSING) -> bool:
        """A boolean."""
        value = self.raw(name, default)
        if not isinstance(value, bool):
            raise self.fail(name, f"must be true or false, got {_show(value)}.")
        return value

    def integer(self, name: str, *, default: Any = MISSING, minimum: int | None = None,
                maximum: int | None = None) -> int:
        """An integer within [minimum, maximum]."""
        value = self.raw(name, default)
        if isinstance(value, bool) or not isinstance(value, numbers.Integral):
            raise self.fail(name, f"must be an integer, got {_show(value)}.")
        if minimum is not None and value < minimum:
            raise self.fail(name, f"must be at least {minimum}, got {value}.")
        if maximum is not None and value > maximum:
            raise self.fail(name, f"must be at most {maximum}, got {value}.")
        return int(value)

    def _number(self, value: Any, key: str, what: str) -> float:
        """A finite float from a number or a distribution table."""
        if isinstance(value, dict):
            return self._draw(value, key, what)
        if isinstance(value, bool) or not isinstance(value, numbers.Real):
            raise self.error(f"must be {what}, got {_show(value)}.", key=key)
        out = float(value)
        if not math.isfinite(out):
            raise self.error(f"must be {what} (finite), got {_show(value)}.", key=key)
        return out

    def _draw(self, spec: dict, key: str, what: str) -> float:
        sub = Table(spec, path=self.path, key=key, rng=self.rng)
        centre = sub._number(sub.raw("value"), sub.where("value"), "a number")
        has_sigma, has_half = sub.has("sigma"), sub.has("half_width")
        if has_sigma == has_half:
            raise self.error(
                "a distribution must give exactly one of 'sigma' (normal) or "
                f"'half_width' (uniform) beside 'value', got keys {sorted(spec)}.", key=key)
        spread_key = "sigma" if has_sigma else "half_width"
        spread = sub._number(sub.raw(spread_key), sub.where(spread_key), "a number")
        if spread < 0:
            raise sub.fail(spread_key, f"must be non-negative, got {spread!r}.")
        sub.close()
        if has_sigma:
            return centre + spread * float(self.rng.standard_normal())
        return centre + spread * float(self.rng.uniform(-1.0, 1.0))

    def real(self, name: str, *, default: Any = MISSING, minimum: float | None = None,
             positive: bool = False, nonnegative: bool = False, below: float | None = None,
             what: str = "a number") -> float:
        """A real number (or a distribution drawn now) with optional range checks."""
        if not self.has(name) and default is not MISSING:
            self.raw(name, default)
            return default
        value = self.raw(name)
        out = self._number(value, self.where(name), what)
        drawn = " (drawn)" if isinstance(value, dict) else ""
        if positive and out <= 0:
            raise self.fail(name, f"must be positive, got {out!r}{drawn}.")
        if nonnegative and out < 0:
            raise self.fail(name, f"must be non-negative, got {out!r}{drawn}.")
        if minimum is not None and out < minimum:
            raise self.fail(name, f"must be at least {minimum!r}, got {out!r}{drawn}.")
        if below is not None and out >= below:
            raise self.fail(name, f"must be less than {below!r}, got {out!r}{drawn}.")
        return out

    def vector(self, name: str, size: int | Sequence[int], *,
               default: Any = MISSING, unit: bool = False) -> np.ndarray:
        """A vector of `size` numbers (each may be a distribution)."""
        if not self.has(name) and default is not MISSING:
            self.raw(name, default)
            return None if default is None else np.array(default, dtype=float)
        value = self.raw(name)
        return self.vector_value(value, self.where(name), size, unit=unit)

    def vector_value(self, value: Any, key: str, size: int | Sequence[int], *,
                     unit: bool = False) -> np.ndarray:
        """`value` as a vector of `size` numbers; `key` locates it in messages."""
        sizes = (size,) if isinstance(size, int) else tuple(size)
        want = " or ".join(str(s) for s in sizes)
        if not isinstance(value, list) or len(value) not in sizes:
            raise self.error(f"must be an array of {want} numbers, got {_show(value)}.",
                             key=key)
        out = np.array([self._number(v, f"{key}[{i}]", "a number")
                        for i, v in enumerate(value)])
        if unit:
            norm = float(np.linalg.norm(out))
            if norm == 0.0:
                raise self.error(f"must be a non-zero direction, got {_show(value)}.",
                                 key=key)
            out = out / norm
        return out

    def real_list(self, name: str, *, default: Any = MISSING) -> np.ndarray:
        """An array of any length of numbers (polynomial coefficients)."""
        if not self.has(name) and default is not MISSING:
            self.raw(name, default)
            return np.array(default, dtype=float)
        value = self.raw(name)
        if isinstance(value, numbers.Real) and not isinstance(value, bool):
            value = [value]
        if not isinstance(value, list):
            raise self.fail(name, f"must be an array of numbers, got {_show(value)}.")
        key = self.where(name)
        return np.array([self._number(v, f"{key}[{i}]", "a number")
                         for i, v in enumerate(value)], dtype=float)

    def angle(self, name: str, *, default: Any = MISSING, random: bool = False) -> float:
        """An angle given in degrees, returned in radians; ``"random"`` if allowed."""
        if not self.has(name) and default is not MISSING:
            self.raw(name, default)
            return default
        value = self.raw(name)
        if random and isinstance(value, str) and value.strip().lower() == "random":
            return float(self.rng.uniform(0.0, 2.0 * math.pi))
        if isinstance(value, str):
            extra = " or \"random\"" if random else ""
            raise self.fail(name, f"must be an angle in degrees{extra}, got {_show(value)}.")
        return math.radians(self._number(value, self.where(name), "an angle in degrees"))
