"""Exceptions with messages that name what is wrong and how to fix it."""


class OrigamiSymError(Exception):
    """Base class of every error this package raises on purpose."""


class DesignError(OrigamiSymError, ValueError):
    """A design violates one of the paper's admissibility conditions.

    ``condition`` is the equation label (e.g. ``eq:tangentsConstraints``),
    ``value`` the offending value, ``hint`` how to fix it.
    """

    def __init__(self, condition, message, value=None, hint=None):
        self.condition = condition
        self.value = value
        self.hint = hint
        text = f"{condition}: {message}"
        if value is not None:
            text += f" (value: {value})"
        if hint:
            text += f". Fix: {hint}"
        super().__init__(text)


class InexactDesignError(OrigamiSymError):
    """Exact verification was requested for a design with floating-point entries."""


class ParseError(OrigamiSymError, ValueError):
    """A DESIGN string or file could not be parsed safely."""


class IntervalError(OrigamiSymError, ValueError):
    """A value of theta lies outside the mechanism interval (theta-, theta+)."""


class BarHingeError(OrigamiSymError, ValueError):
    """Bad input to the bar-and-hinge model or the recovery construction (cell size, fields,
    exponents, vertex arrays); the message names the quantity and its value."""


class PlateError(OrigamiSymError, ValueError):
    """Bad input to the effective plate solver (mesh, scene, penalties), or a load that drives
    theta out of the mechanism interval; the message names the quantity and its value."""


class SceneError(BarHingeError):
    """A bad relaxation scene (boundary conditions, loads, scene file); the message names the key,
    side or value that is wrong."""
