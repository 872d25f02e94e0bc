"""Package exceptions: every bad input names the parameter and what was expected."""

from __future__ import annotations


class KpverifyError(Exception):
    """Base class of every error kpverify raises on purpose."""


class _BadParameter(KpverifyError):
    """Shared constructor: ``str(err)`` reads ``<parameter>: expected <expected>, got <got>``."""

    def __init__(self, parameter: str, expected: str, got: object = None):
        self.parameter = parameter
        self.expected = expected
        self.got = got
        msg = f"{parameter}: expected {expected}"
        if got is not None:
            msg += f", got {_short(got)}"
        super().__init__(msg)


class ParameterError(_BadParameter, ValueError):
    """A parameter has the right type but an inadmissible value.

    ``str(err)`` reads ``<parameter>: expected <expected>, got <got>``.
    """


class ParameterTypeError(_BadParameter, TypeError):
    """A parameter has the wrong type or shape."""


def renamed(exc: KpverifyError, parameter: str) -> KpverifyError:
    """A copy of ``exc`` (same class, expected and got) naming ``parameter`` instead.

    Used where a nested description is read (``operator.left.x``, ``signal.value``,
    ``initial.w0``): the inner constructor names its own argument, the reader the field.
    """
    if not isinstance(exc, _BadParameter):
        return exc
    new = type(exc)(parameter, exc.expected, exc.got)
    new.__cause__ = exc.__cause__
    return new


def prefixed(exc: KpverifyError, prefix: str) -> KpverifyError:
    """``exc`` naming ``<prefix>.<parameter>``, unless its parameter already starts with ``prefix``."""
    name = getattr(exc, "parameter", None)
    if name is None or name == prefix or name.startswith((prefix + ".", prefix + "[", prefix + " (")):
        return exc
    return renamed(exc, f"{prefix}.{name}")


def _short(value: object, limit: int = 200) -> str:
    """``repr(value)``, cut to ``limit`` characters (a file path plus the reason fits)."""
    text = repr(value)
    return text if len(text) <= limit else text[: limit - 3] + "..."
