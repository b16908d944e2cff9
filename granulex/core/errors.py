"""Typed errors and warnings (layer core). Every message names what was wrong, the value, and what
was expected."""

from __future__ import annotations


class GranulexError(Exception):
    """Base class of every error granulex raises on purpose. Errors pickle with their fields
    (a sweep's cases travel between processes)."""

    def __reduce__(self):
        return type(self), getattr(self, "_init_args", self.args)


class InputError(GranulexError, ValueError):
    """Bad input of any kind: ``field`` names what was wrong (a scene field, a function argument
    or a command-line option), ``value`` is what was given and ``expected`` says what would do.
    The command line reports it in one line and exits with code 2."""

    def __init__(self, field: str, value, expected: str):
        self.field = field
        self.value = value
        self.expected = expected
        super().__init__(f"{field} = {_shown(value)}: expected {expected}")
        self._init_args = (field, value, expected)


def _shown(value) -> str:
    if value is _MISSING:
        return "missing"
    if isinstance(value, dict):
        return "[a table]"
    return repr(value)


class SceneError(InputError):
    """An invalid scene: a field with a wrong value, dimension or type, or a missing field."""


class OptionError(InputError):
    """A bad argument of a function or option of the command line (a grid size, a tolerance,
    a path, a figure number)."""


class UnknownKeyError(SceneError, KeyError):
    """A key a table does not have: names the key, its closest known key and the known ones."""

    def __init__(self, field: str, value, known, suggestion: str | None):
        self.known = list(known)
        self.suggestion = suggestion
        hint = f"did you mean {suggestion!r}? " if suggestion else ""
        SceneError.__init__(self, field, value, f"a known key ({hint}known: {', '.join(self.known)})")
        self.args = (f"{field} = {_shown(value)}: unknown key; {hint}(known: {', '.join(self.known)})",)
        self._init_args = (field, value, known, suggestion)

    def __str__(self):  # KeyError would otherwise quote the message
        return self.args[0]


class _Missing:
    def __repr__(self):
        return "missing"


_MISSING = _Missing()
MISSING = _MISSING


class UnknownNameError(SceneError, KeyError):
    """A plug-in name that no registry entry matches (with a 'did you mean')."""

    def __init__(self, field: str, value: str, group: str, known, suggestions, family_of_value: str | None = None):
        self.group = group
        self.known = sorted(known)
        self.suggestions = list(suggestions)
        hint = f"; did you mean {self.suggestions[0]!r}?" if self.suggestions else ""
        if family_of_value:
            hint += f" ({value!r} is {family_of_value})"
        expected = f"one of the registered {group} ({', '.join(self.known)}){hint}"
        SceneError.__init__(self, field, value, expected)
        self._init_args = (field, value, group, known, suggestions, family_of_value)

    def __str__(self):  # KeyError would otherwise quote the message
        return Exception.__str__(self)


class ConvergenceError(GranulexError, RuntimeError):
    """The solver could not reach the requested residual.

    ``residual_history`` holds the scaled residual norm of every Newton iterate of the last
    attempt; ``hint`` names the likely cause.
    """

    def __init__(self, message: str, residual_history, hint: str = "", last_iterate=None):
        self.residual_history = list(residual_history)
        self.hint = hint
        self.last_iterate = last_iterate  # the unknown vector of the last Newton iterate, if any
        final = self.residual_history[-1] if self.residual_history else float("nan")
        self.final_residual = final
        text = f"{message} (final residual {final:.3e})"
        if hint:
            text += f": {hint}"
        super().__init__(text)
        self._init_args = (message, residual_history, hint, last_iterate)


class CaseCrash(GranulexError, RuntimeError):
    """One case of a sweep ended by something other than a granulex error: a bug raised in
    the case, or the process solving it died. The sweep goes on; the case is a row with this
    error, and it is computed again when the sweep is resumed."""

    def __init__(self, message: str, details: str = ""):
        self.details = details  # the traceback, where there was one
        super().__init__(message)
        self._init_args = (message, details)


class ClosureValidityWarning(UserWarning):
    """A closure is evaluated outside the range its correlation was fitted on (solutions also
    list these in their ``warnings``)."""
