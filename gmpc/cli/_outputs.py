"""Options shared by the commands that write reports: --plot, --csv, --qif."""

from __future__ import annotations

from collections.abc import Callable
from typing import Any

import click

__all__ = ["plot_option", "csv_option", "check_outputs"]


def plot_option(what: str) -> Callable[[Any], Any]:
    """The ``--plot FILE`` option; `what` says what the plot shows."""
    return click.option("--plot", "plot_file", type=click.Path(dir_okay=False),
                        default=None, metavar="FILE",
                        help=f"Also draw {what} to FILE (.png or .svg).")


def csv_option(what: str) -> Callable[[Any], Any]:
    """The ``--csv FILE`` option; `what` says what the table holds."""
    return click.option("--csv", "csv_file", type=click.Path(dir_okay=False),
                        default=None, metavar="FILE",
                        help=f"Also write {what} to FILE as CSV.")


def check_outputs(*, plot_file: str | None = None, csv_file: str | None = None,
                  qif_file: str | None = None) -> None:
    """Check the output paths before any work, so a typo costs no computation."""
    from pathlib import Path

    from ..errors import InvalidInputError
    from ..reports import check_plot_path

    if plot_file is not None:
        check_plot_path(plot_file, name="--plot")
    for option, path in (("--csv", csv_file), ("--qif", qif_file)):
        if path is not None:
            folder = Path(path).parent
            if folder != Path() and not folder.is_dir():
                raise InvalidInputError(f"{option} ({path!r}): the folder {str(folder)!r} "
                                        "does not exist.")
