"""The project's error for bad input: a file, field, option or value a user gave.

``phri-demo`` prints an :class:`InputError` as one line naming what is wrong (exit code 2);
any other exception is a bug and keeps its traceback. It is a ``ValueError``, so code that
catches ``ValueError`` keeps working.
"""


class InputError(ValueError):
    pass


class MissingInputError(FileNotFoundError):
    """A file the user named is not there (a ``FileNotFoundError``, printed as one line)."""


USER_ERRORS = (InputError, MissingInputError)
