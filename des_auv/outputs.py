"""Output paths, checked before any work is done, and written with errors that name them.

A command that will write ``-o OUT`` checks OUT first (:func:`check_output_file`,
:func:`check_output_dir`): a folder where a file is wanted, a file where a folder is
wanted, a missing or read-only parent — each is a usage error (exit 2) said at once, not
a traceback after minutes of work.
"""

from __future__ import annotations

import os
from pathlib import Path

from .errors import UsageError

__all__ = ["check_output_file", "check_output_dir", "write_text", "write_bytes"]


def check_output_file(path: str | Path, what: str = "output") -> Path:
    """``path`` can be written as a file: it is not a folder and its folder exists and is
    writable."""
    p = Path(path)
    if str(path) == "":
        raise UsageError(f"the {what} path is empty")
    if p.is_dir():
        raise UsageError(f"{path}: is a folder; the {what} must be a file")
    parent = p.parent if str(p.parent) else Path(".")
    if not parent.exists():
        raise UsageError(f"{path}: the folder {parent} does not exist")
    if not parent.is_dir():
        raise UsageError(f"{path}: {parent} is not a folder")
    if not os.access(parent, os.W_OK):
        raise UsageError(f"{path}: the folder {parent} is not writable")
    if p.exists() and not os.access(p, os.W_OK):
        raise UsageError(f"{path}: exists and is not writable")
    return p


def check_output_dir(path: str | Path, what: str = "output folder") -> Path:
    """``path`` is, or can be made, a writable folder (made now, with its parents)."""
    p = Path(path)
    if str(path) == "":
        raise UsageError(f"the {what} path is empty")
    if p.exists() and not p.is_dir():
        raise UsageError(f"{path}: is a file; the {what} must be a folder")
    for up in [p, *p.parents]:
        if up.exists():
            if not up.is_dir():
                raise UsageError(f"{path}: {up} is a file, not a folder")
            if not os.access(up, os.W_OK):
                raise UsageError(f"{path}: {up} is not writable")
            break
    try:
        p.mkdir(parents=True, exist_ok=True)
    except OSError as exc:
        raise UsageError(f"{path}: cannot make the {what}: {exc.strerror or exc}") from None
    return p


def write_text(path: str | Path, text: str) -> None:
    check_output_file(path)
    try:
        Path(path).write_text(text, encoding="utf-8")
    except OSError as exc:
        raise UsageError(f"{path}: cannot write: {exc.strerror or exc}") from None


def write_bytes(path: str | Path, data: bytes) -> None:
    check_output_file(path)
    try:
        Path(path).write_bytes(data)
    except OSError as exc:
        raise UsageError(f"{path}: cannot write: {exc.strerror or exc}") from None
