"""Output files that never lose data: atomic replacement, and never over an input.

Every file gmpc writes goes through :func:`atomic_path` (or the two helpers built on
it). The content goes to a temporary file in the target's own folder, which is renamed
over the target only when it is complete, so a failure, a full disk or Ctrl-C leaves
either the old file or the new one, never half of either.

:func:`check_not_input` is the other half of the rule: a command names its inputs and
its outputs, and an output that is one of the inputs (by identity of the file, so
``./x.csv``, ``x.csv`` and a hard link are the same) is refused before any work.
"""

from __future__ import annotations

import os
import tempfile
from collections.abc import Iterable, Iterator, Mapping
from contextlib import contextmanager
from pathlib import Path

from .errors import InvalidInputError

__all__ = ["atomic_path", "write_text_atomic", "write_bytes_atomic", "same_file",
           "check_not_input"]

PathLike = str | os.PathLike[str]


@contextmanager
def atomic_path(path: PathLike) -> Iterator[Path]:
    """Yield a temporary path beside `path`; rename it over `path` on success.

    The caller writes the whole output to the yielded path (any writer that takes a
    file name works: ``savefig``, lxml, ``numpy.save``). On an exception, including
    ``KeyboardInterrupt``, the temporary file is removed and `path` is untouched.
    """
    target = Path(path)
    folder = target.parent if str(target.parent) else Path()
    fd, tmp = tempfile.mkstemp(prefix=f".{target.name}.", suffix=".part", dir=folder)
    os.close(fd)
    tmp_path = Path(tmp)
    try:
        yield tmp_path
        # mkstemp creates the file 0600; give it the permissions a plain open() would.
        umask = os.umask(0)
        os.umask(umask)
        os.chmod(tmp_path, 0o666 & ~umask)
        os.replace(tmp_path, target)
    except OSError as exc:
        tmp_path.unlink(missing_ok=True)
        if exc.filename in (None, tmp, str(tmp_path)):
            # a full disk or a size limit: name the output, not its temporary file
            raise type(exc)(exc.errno, exc.strerror, str(target)) from None
        raise
    except BaseException:
        tmp_path.unlink(missing_ok=True)
        raise


def write_text_atomic(path: PathLike, text: str, *, encoding: str = "utf-8",
                      newline: str | None = None) -> Path:
    """Write `text` to `path` atomically; return the path."""
    with atomic_path(path) as tmp:
        with open(tmp, "w", encoding=encoding, newline=newline) as fh:
            fh.write(text)
    return Path(path)


def write_bytes_atomic(path: PathLike, data: bytes) -> Path:
    """Write `data` to `path` atomically; return the path."""
    with atomic_path(path) as tmp:
        tmp.write_bytes(data)
    return Path(path)


def same_file(a: PathLike, b: PathLike) -> bool:
    """Whether `a` and `b` name the same file (an absent `a` or `b` is no file)."""
    try:
        return os.path.samefile(a, b)
    except OSError:
        return False


def check_not_input(outputs: Mapping[str, PathLike | None],
                    inputs: Iterable[PathLike | None]) -> None:
    """Refuse any output that is one of the inputs, before any work is done.

    Parameters
    ----------
    outputs : mapping
        The option or parameter name (``"--csv"``, ``"path"``) of each output, to its
        path; None (an output not asked for) is skipped.
    inputs : iterable of path
        The files the command reads; None is skipped.

    Raises
    ------
    InvalidInputError
        Naming the option and the input it would replace.
    """
    ins = [p for p in inputs if p is not None]
    for option, out in outputs.items():
        if out is None:
            continue
        for src in ins:
            if same_file(out, src):
                raise InvalidInputError(
                    f"{option} ({str(out)!r}) is one of this command's inputs "
                    f"({str(src)!r}); choose another file so that the input is kept."
                )
