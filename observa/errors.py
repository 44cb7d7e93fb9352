"""One error hierarchy: the CLI turns every ``ObservaError`` into exit code 2."""

from __future__ import annotations


class ObservaError(Exception):
    """Base class of every error observa raises on purpose."""


class LayoutError(ObservaError, ValueError):
    """A layout file that cannot be read or does not make sense.

    Carries every problem found, each already prefixed with the file and the
    key path (``sub.toml: sensors[2].position: expected 3 numbers, got 2``),
    so that one run reports them all.
    """

    def __init__(self, problems: list[str]):
        self.problems = list(problems)
        super().__init__("\n".join(self.problems))


class InputError(ObservaError, ValueError):
    """An analysis input that does not make sense: an operating point, a
    motion, a duration.  Says what is wrong in the analysis's own words;
    ``about`` names the input (``"ref"``, ``"targets"``; None: the message
    says it all), and the command line adds which option carried it."""

    def __init__(self, message: str = "", about: str | None = None):
        super().__init__(message)
        self.about = about


class ResourceError(InputError):
    """An input that would need more memory than a run can have (a
    simulation of 10^12 samples, a symbolic matrix of millions of entries).
    Refused before any allocation, with the limit and what to lower."""
