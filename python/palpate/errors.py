"""The exceptions palpate raises: each names what it is about."""

from __future__ import annotations

from typing import Optional


class PalpateError(Exception):
    """Base of palpate's errors; ``str(error)`` is the library's message."""

    def __init__(self, message: str):
        super().__init__(message)
        self.message = message

    def __str__(self) -> str:
        return self.message


class ScenarioError(PalpateError, ValueError):
    """A scenario that cannot be used.

    ``file`` is the scenario file the error is in, and ``field`` the dotted
    field it is on (``camera.fx``, ``robot.urdf``), or None when the file
    itself cannot be read.
    """

    def __init__(self, message: str, file: Optional[str] = None, field: Optional[str] = None):
        super().__init__(message)
        self.file = file
        self.field = field

    def __reduce__(self):
        return (type(self), (self.message, self.file, self.field))


class StudyError(PalpateError, ValueError):
    """A run that cannot start: a trial that does not exist, an output file
    that would overwrite an input, a journal to resume that is not there, a
    world that cannot be built. The message names the argument or the file."""


class Interrupted(KeyboardInterrupt):
    """Ctrl-C stopped a study: the trials in flight finished and are in the
    journal (finish with ``resume=True``); ``report`` holds those that ran."""

    def __init__(self, report):
        super().__init__("interrupted: %d trials finished" % len(report.trials))
        self.report = report
