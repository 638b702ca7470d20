"""The project's own errors for bad input: a stage's entry point prints the message as one line and exits
with the error's `exit_code` (src/entry.py). Library code at every layer raises them, so they live at the
bottom, with the other core modules."""

from __future__ import annotations


class StageError(Exception):
    """Bad input or configuration: the message says what and where; exits with code 2."""


class NotBuiltError(StageError):
    """A stage or feature that a later issue builds; exits with code 3."""

    exit_code = 3
