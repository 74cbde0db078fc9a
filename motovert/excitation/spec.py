"""Road profiles from plain descriptions: a kind and its keywords (the command line, files).

:func:`profile_from_spec` builds the deterministic profiles and the sampled one;
:func:`road_from_spec` adds the ISO 8608 random road (``"iso"``).
``profile_from_spec(**p.to_dict())`` rebuilds every analytic profile ``p``.
"""

__all__ = ["PROFILE_KINDS", "profile_from_spec", "ROAD_KINDS", "road_from_spec"]

from motovert._validate import check_choice
from motovert.errors import InputError
from motovert.excitation.random_road import RandomRoad
from motovert.excitation.samples import Samples, parse_float
from motovert.excitation.shapes import CosineBump, Ramp, Sine, Step, Sweep

# --------------------------------------------------------------------------- factory
PROFILE_CLASSES = (Step, Ramp, CosineBump, Sine, Sweep, Samples)

# kind -> (builder, required keywords, optional keywords)
_SPECS = {
    "step": (Step, ("height",), ("x0", "rise_length")),
    "ramp": (None, ("length",), ("height", "slope_value", "x0")),
    "bump": (CosineBump, ("height", "length"), ("x0",)),
    "sine": (Sine, ("amplitude", "wavelength"), ("phase", "x0")),
    "sweep": (Sweep, ("amplitude", "wavelength_start", "wavelength_end", "length"), ("x0",)),
    "file": (Samples.from_csv, ("path",), ()),
}

#: The kinds :func:`profile_from_spec` knows.
PROFILE_KINDS = tuple(_SPECS)


def _number(value):
    """A string from the command line as a float if it reads as one; anything else as is."""
    if isinstance(value, str):
        parsed = parse_float(value.strip())
        return value if parsed is None else parsed
    return value


def profile_from_spec(kind, **kwargs):
    """Build a profile from its kind and keywords, e.g. from the command line.

    Parameters
    ----------
    kind : str
        One of :data:`PROFILE_KINDS`: ``"step"`` (height, [x0, rise_length]),
        ``"ramp"`` (length and either height or slope_value, [x0]), ``"bump"``
        (height, length, [x0]), ``"sine"`` (amplitude, wavelength, [phase, x0]),
        ``"sweep"`` (amplitude, wavelength_start, wavelength_end, length, [x0]) or
        ``"file"`` (path: see :meth:`Samples.from_csv`).
    **kwargs
        The keywords of that kind, in the units of the classes; numbers may be given as
        strings (``"0.05"``).

    Returns
    -------
    Profile

    Raises
    ------
    InputError
        For an unknown kind (listing the valid ones), a missing or an unknown keyword
        (naming it), or a bad value.

    Notes
    -----
    ``profile_from_spec(**p.to_dict())`` rebuilds every analytic profile ``p``.

    Examples
    --------
    >>> profile_from_spec("bump", height="0.05", length=0.5)
    CosineBump(height=0.05, length=0.5, x0=0.0)
    """
    check_choice(kind, "road profile kind", PROFILE_KINDS)
    builder, required, optional = _SPECS[kind]
    takes = ", ".join(required + optional)
    for key in kwargs:
        if key not in required + optional:
            raise InputError(f"road profile {kind!r} has no keyword {key!r}; it takes: {takes}")
    for key in required:
        if key not in kwargs:
            raise InputError(f"road profile {kind!r} needs keyword {key!r}; it takes: {takes}")
    if kind == "file":
        return builder(kwargs["path"])
    values = {key: _number(value) for key, value in kwargs.items()}
    if kind == "ramp":
        if ("height" in values) == ("slope_value" in values):
            raise InputError("road profile 'ramp' needs keyword 'height' or 'slope_value' "
                             f"(one of them, not both); it takes: {takes}")
        if "slope_value" in values:
            return Ramp.from_slope(**values)
        return Ramp(**values)
    return builder(**values)

#: Road kinds :func:`road_from_spec` knows: those of :func:`profile_from_spec`
#: and ``"iso"`` (an ISO 8608 random road, :class:`RandomRoad`).
ROAD_KINDS = (*PROFILE_KINDS, "iso")

def road_from_spec(kind, **kwargs):
    """A road profile from its kind and keywords: :func:`profile_from_spec`
    plus ``"iso"`` (keywords of :class:`RandomRoad`).

    Examples
    --------
    >>> road_from_spec("iso", road_class="B", seed=3).to_dict()["road_class"]
    'B'
    >>> road_from_spec("bump", height=0.05, length=0.5)
    CosineBump(height=0.05, length=0.5, x0=0.0)
    """
    if kind == "iso":
        allowed = ("road_class", "seed", "band", "n_waves", "bound")
        unknown = [k for k in kwargs if k not in allowed]
        if unknown:
            raise InputError(f"road profile 'iso' has no keyword {unknown[0]!r}; it takes: "
                             f"{', '.join(allowed)}")
        return RandomRoad(**kwargs)
    return profile_from_spec(kind, **kwargs)
