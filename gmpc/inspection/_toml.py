"""A small TOML writer for the sidecar run files the program generator writes.

It covers what run files hold: strings, booleans, integers, finite floats, arrays of
those, inline tables inside arrays, nested tables and arrays of tables. ``tomllib``
reads back exactly what it writes (a test checks the round trip).
"""

from __future__ import annotations

import math
import re
from typing import Any

__all__ = ["dumps_toml"]

_BARE = re.compile(r"[A-Za-z0-9_-]+\Z")


def _key(k: str) -> str:
    return k if _BARE.match(k) else '"' + _escape(k) + '"'


def _escape(s: str) -> str:
    return s.replace("\\", "\\\\").replace('"', '\\"').replace("\n", "\\n")


def _value(v: Any) -> str:
    if isinstance(v, bool):
        return "true" if v else "false"
    if isinstance(v, int):
        return str(v)
    if isinstance(v, float):
        if not math.isfinite(v):
            raise ValueError(f"TOML run files hold finite numbers, got {v!r}.")
        return repr(v)
    if isinstance(v, str):
        return '"' + _escape(v) + '"'
    if isinstance(v, list | tuple):
        return "[" + ", ".join(_value(x) for x in v) + "]"
    if isinstance(v, dict):
        return "{ " + ", ".join(f"{_key(k)} = {_value(x)}" for k, x in v.items()) + " }"
    if hasattr(v, "item"):  # numpy scalars
        return _value(v.item())
    raise ValueError(f"cannot write {type(v).__name__} to TOML.")


def _is_table_array(v: Any) -> bool:
    return isinstance(v, list) and bool(v) and all(isinstance(x, dict) for x in v)


def _emit(data: dict, prefix: str, out: list[str]) -> None:
    plain = [(k, v) for k, v in data.items()
             if not isinstance(v, dict) and not (_is_table_array(v) and prefix != "~inline")]
    tables = [(k, v) for k, v in data.items() if isinstance(v, dict)]
    arrays = [(k, v) for k, v in data.items() if _is_table_array(v)]
    for k, v in plain:
        out.append(f"{_key(k)} = {_value(v)}")
    for k, v in tables:
        name = f"{prefix}.{_key(k)}" if prefix else _key(k)
        out.append("")
        out.append(f"[{name}]")
        _emit(v, name, out)
    for k, v in arrays:
        name = f"{prefix}.{_key(k)}" if prefix else _key(k)
        for item in v:
            out.append("")
            out.append(f"[[{name}]]")
            _emit(item, name, out)


def dumps_toml(data: dict, *, header: str = "") -> str:
    """TOML text of `data`, after `header` (comment lines)."""
    out: list[str] = [f"# {line}".rstrip() for line in header.splitlines()]
    if out:
        out.append("")
    _emit(data, "", out)
    return "\n".join(out).lstrip("\n") + "\n"
