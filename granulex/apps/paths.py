"""Where the commands write: output paths checked (and their directories created) before any
work, so that a path mistake is bad input (exit 2), never a traceback after the work."""

from __future__ import annotations

import os
from pathlib import Path

from ..core.errors import OptionError


def output_directory(option: str, path, create: bool = True) -> Path:
    """A directory to write into (not an existing file), created now or, with ``create`` False,
    only checked: where it does not exist yet, its nearest existing parent must be a writable
    directory (so that a failed command leaves nothing behind)."""
    out = Path(path)
    if out.exists() and not out.is_dir():
        raise OptionError(option, str(path), "a directory to write into (it is a file)")
    if not create:
        parent = next(p for p in (out, *out.absolute().parents) if p.exists())
        if not parent.is_dir() or not os.access(parent, os.W_OK):
            raise OptionError(option, str(path), f"a directory that can be created ({parent} is not writable)")
        return out
    try:
        out.mkdir(parents=True, exist_ok=True)
    except OSError as err:
        raise OptionError(option, str(path), f"a directory that can be created ({err.strerror})") from None
    return out


def output_file(option: str, path, suffix: str = "", default_name: str = "") -> Path:
    """A file to write, its directory created if needed: ``path`` itself, with ``suffix`` added
    when its name has none, or ``default_name`` inside it when it is a directory (an existing
    one, or one written with a trailing slash)."""
    out = Path(path)
    if out.is_dir() or str(path).endswith(("/", "\\")):
        if not default_name:
            raise OptionError(option, str(path), "a file to write (it is a directory)")
        return output_directory(option, out) / default_name
    if suffix and not out.suffix:
        out = out.with_suffix(suffix)
    output_directory(option, out.parent)
    return out
