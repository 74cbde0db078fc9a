"""The exceptions motovert raises.

Every exception subclasses a built-in (mostly :class:`ValueError`), so code that
already catches ``ValueError`` keeps working, and every message speaks physics:
it names the culprit, its unit and the valid range, e.g.
``"front suspension stiffness k_sf must be > 0 [N/m], got -1.0"``.

The command line turns any :class:`MotovertError` into one line on stderr and a
non-zero exit status.
"""

__all__ = [
    "MotovertError",
    "GraphError",
    "ParameterError",
    "UnknownParameterError",
    "InputError",
    "UnstableSystemError",
    "ConvergenceError",
]


class MotovertError(Exception):
    """Base class of every error motovert raises on purpose."""


class GraphError(MotovertError, ValueError):
    """A linear graph that cannot be formulated: bad topology or element."""


class ParameterError(MotovertError, ValueError):
    """A physical parameter that is missing, unknown, non-finite or out of range."""


class UnknownParameterError(ParameterError, KeyError):
    """A parameter key that a set does not have (a ``KeyError`` too, so mappings behave)."""

    def __str__(self):  # KeyError would quote the message
        return str(self.args[0]) if self.args else ""


class InputError(MotovertError, ValueError):
    """A bad analysis input: speed, frequency band, road class, signal name, file."""


class UnstableSystemError(MotovertError, ValueError):
    """A system (e.g. a closed loop) that is unstable where stability is required."""


class ConvergenceError(MotovertError, RuntimeError):
    """A numerical procedure (static equilibrium, integration) that did not converge."""
