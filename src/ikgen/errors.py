"""The one root exception of ikgen, and its subclasses.

Every error a user can cause is an `IkgenError`; the CLI prints its message on one line and exits non-zero.
"""

from __future__ import annotations


class IkgenError(Exception):
    """Root of every error ikgen raises on purpose."""

    exit_code = 1


class UsageError(IkgenError):
    """A command-line argument is wrong (a count, a number, a choice)."""

    exit_code = 2


class RobotFileError(IkgenError):
    """A robot file is malformed. The message names the file, the field and the problem."""

    exit_code = 2

    def __init__(self, path: str, field: str, problem: str):
        self.path = path
        self.field = field
        self.problem = problem
        where = f"{path}: {field}: " if field else f"{path}: "
        super().__init__(where + problem)


class DerivationError(IkgenError):
    """No closed-form solution was found, or the time limit ran out."""

    exit_code = 3


class DerivationTimeout(DerivationError):
    """The closed-form search ran past its time limit (a six-joint pose task then takes the general path)."""


class VerificationError(IkgenError):
    """A generated solver failed its numeric checks."""

    exit_code = 4


class ConversionError(IkgenError):
    """A converted model (e.g. the DH table of a URDF chain) does not reproduce its source: a bug."""

    exit_code = 1
