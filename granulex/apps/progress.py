"""Progress of long commands: a tqdm bar on a terminal, one plain line per step otherwise.

Every command that can take more than a couple of seconds reports its steps, through
:func:`steps` (steps taken in order) or :class:`Progress` (steps that finish in any order, as
the cases of a parallel sweep do); ``--quiet`` silences both (:func:`set_quiet`). Output goes
to stderr, so that a command's results on stdout stay clean.
"""

from __future__ import annotations

import sys

_quiet = False


def set_quiet(quiet: bool) -> None:
    global _quiet
    _quiet = bool(quiet)


def quiet() -> bool:
    """Whether progress is silenced (``granulex --quiet``)."""
    return _quiet


class Progress:
    """``with Progress(total, desc, done=k) as p: p.advance(label)`` for each step: a tqdm bar
    when stderr is a terminal, else a line "desc [k/n] label"; nothing when quiet. ``done``
    steps count as finished from the start (a resumed sweep)."""

    def __init__(self, total: int, desc: str, done: int = 0):
        self.total, self.desc, self.count = total, desc, done
        self._bar = None

    def __enter__(self):
        if not _quiet and self.total and sys.stderr.isatty():
            from tqdm import tqdm

            self._bar = tqdm(total=self.total, initial=self.count, desc=self.desc, file=sys.stderr, leave=False,
                             dynamic_ncols=True)
        return self

    def advance(self, label: str = "") -> None:
        self.count += 1
        if self._bar is not None:
            self._bar.set_postfix_str(label, refresh=False)
            self._bar.update(1)
        elif not _quiet:
            print(f"{self.desc} [{self.count}/{self.total}] {label}", file=sys.stderr, flush=True)

    def __exit__(self, *exc):
        if self._bar is not None:
            self._bar.close()
        return False


def steps(items, desc: str, label=str):
    """Iterate over ``items`` showing progress as each step starts (see :class:`Progress`)."""
    items = list(items)
    with Progress(len(items), desc) as progress:
        for item in items:
            progress.advance(label(item))
            yield item


def note(message: str) -> None:
    """A one-line status message on stderr (unless quiet)."""
    if not _quiet:
        print(message, file=sys.stderr, flush=True)
