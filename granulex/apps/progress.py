"""Progress of long commands: a tqdm bar on a terminal, one plain line per step otherwise.

Every command that can take more than a couple of seconds reports its steps through
:func:`steps`; ``--quiet`` silences it (:func:`set_quiet`). Output goes to stderr, so that a
command's results on stdout stay clean.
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


def steps(items, desc: str, label=str):
    """Iterate over ``items`` showing progress: a tqdm bar when stderr is a terminal, else a
    line "desc [k/n] label(item)" as each step starts; nothing when quiet."""
    items = list(items)
    if _quiet or not items:
        yield from items
        return
    if sys.stderr.isatty():
        from tqdm import tqdm

        with tqdm(items, desc=desc, file=sys.stderr, leave=False, dynamic_ncols=True) as bar:
            for item in bar:
                bar.set_postfix_str(label(item), refresh=True)
                yield item
        return
    for k, item in enumerate(items, 1):
        print(f"{desc} [{k}/{len(items)}] {label(item)}", file=sys.stderr, flush=True)
        yield item


def note(message: str) -> None:
    """A one-line status message on stderr (unless quiet)."""
    if not _quiet:
        print(message, file=sys.stderr, flush=True)
