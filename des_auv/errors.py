"""One exception root for des-auv, with subclasses that name the culprit.

Following ESCET's convention the CLI maps these to exit codes: a :class:`DesError`
raised for user input is exit 2 (bad input or usage); anything else is an internal
error, exit 3.  Messages are written so that ``f"error: {exc}"`` is a complete,
one-line diagnostic (``error: specs/G.yaml:14: transition uses unknown event 's99'``).
"""

from __future__ import annotations

__all__ = ["DesError", "ValidationError", "SpecError", "UsageError", "InformationLostWarning"]


class DesError(Exception):
    """Root of every error des-auv raises on purpose."""


class ValidationError(DesError):
    """An automaton's data is inconsistent.

    ``kind`` and ``index`` say where: ``kind`` is one of ``"state"``, ``"event"``,
    ``"transition"``, ``"initial"``, ``"marked"``, ``"progress"`` and ``index`` the
    position in the list the caller gave, so a loader can turn it into a line number.
    """

    def __init__(self, message: str, kind: str = "", index: int | None = None) -> None:
        super().__init__(message)
        self.message = message
        self.kind = kind
        self.index = index

    def __reduce__(self) -> tuple[type, tuple[str, str, int | None]]:
        # picklable (a worker process's error crosses back to its pool whole)
        return (type(self), (self.message, self.kind, self.index))


class SpecError(DesError):
    """A file could not be read as an automaton; carries the file and line."""

    def __init__(self, path: str, line: int | None, message: str) -> None:
        self.path = path
        self.line = line
        self.message = message
        where = f"{path}:{line}" if line is not None else path
        super().__init__(f"{where}: {message}")

    def __reduce__(self) -> tuple[type, tuple[str, int | None, str]]:
        # picklable: Exception's own pickling would call __init__ with the text alone
        return (type(self), (self.path, self.line, self.message))


class UsageError(DesError):
    """The command line or an API call was used wrongly (unknown name, bad option)."""


class PackagedFallbackWarning(DeprecationWarning):
    """``load("G")`` (a bare name, or ``specs/…`` missing from the working folder) read
    the packaged spec instead of a file.  This fallback goes in the next release: say
    ``load_packaged("G")``, or give a path.  (The command line keeps the fallback and
    says so in a note.)"""


class InformationLostWarning(UserWarning):
    """A writer dropped something the automaton holds (its format cannot carry it): the
    file reads back as a different value.  ``des_auv.save`` warns with it; the CLI says
    it as a note."""
