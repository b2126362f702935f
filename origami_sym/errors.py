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
    """The exact tier (quadratic tower) does not apply to a design: floating-point entries,
    non-constructible entries, or more square roots than the tower cap. Numeric commands
    never raise it; they take the numeric path instead."""


class NonConstructibleError(InexactDesignError):
    """An exact entry is not a constructible number (e.g. cos(1/2), 2**(1/3))."""


class TowerDepthError(InexactDesignError):
    """The design needs more distinct square roots than the exact tower allows."""


class ParseError(OrigamiSymError, ValueError):
    """A DESIGN string or file could not be parsed safely."""


class IntervalError(OrigamiSymError, ValueError):
    """A value of theta lies outside the mechanism interval (theta-, theta+)."""


class BarHingeError(OrigamiSymError, ValueError):
    """Bad input to the bar-and-hinge model or the recovery construction (cell size, fields,
    exponents, vertex arrays); the message names the quantity and its value."""


class FoldError(OrigamiSymError, ValueError):
    """A FOLD file cannot be read or written: bad JSON types, a topology that is not a
    parallelogram grid, inconsistent indices, or a file larger than the bound; the message
    names the property (e.g. ``faces_vertices[12]``) and what is wrong with it."""


class OutputError(OrigamiSymError, ValueError):
    """An output location cannot be used (empty, an existing file where a directory is wanted,
    not writable, a pseudo file system); raised before any computation starts."""


class OptionError(OrigamiSymError, ValueError):
    """An option value out of its range (non-finite, too large, too few levels ...); the message
    names the option as the user wrote it."""


class PlateError(OrigamiSymError, ValueError):
    """Bad input to the effective plate solver (mesh, scene, penalties), or a load that drives
    theta out of the mechanism interval; the message names the quantity and its value."""


class SceneError(BarHingeError):
    """A bad relaxation scene (boundary conditions, loads, scene file); the message names the key,
    side or value that is wrong."""
