"""Result codes and the exceptions every failing call raises."""
import enum


class Result(enum.IntEnum):
    """mlod_result values (mlod.h); negative values are errors."""
    OK = 0
    INVALID_ARGUMENT = -1
    INVALID_HANDLE = -2
    OUT_OF_MEMORY = -3
    VERSION_MISMATCH = -4
    FILE_NOT_FOUND = -5
    IO = -6
    INVALID_FORMAT = -7
    INVALID_DATA = -8
    UNSUPPORTED = -9
    NOT_FOUND = -10
    LIMIT_EXCEEDED = -11
    CALL_ORDER = -12
    INTERNAL = -100


def result_of(code: int):
    """The Result member for `code`, or the int itself for a code this binding does not know."""
    try:
        return Result(code)
    except ValueError:
        return code


class Error(RuntimeError):
    """A failed mlod call. `code` is a Result, `call` the C function, `message` the library's
    logged explanation (naming the file or the argument) or the result's description."""

    def __init__(self, code: int, call: str, message: str):
        self.code = result_of(code)
        self.call = call
        self.message = message
        name = self.code.name if isinstance(self.code, Result) else str(code)
        super().__init__("%s failed (%s): %s" % (call, name, message))


class LibraryNotFoundError(OSError):
    """libmlod was not found; the message lists every place that was tried."""
