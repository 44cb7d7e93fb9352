"""The names the layout file, the command line and the analyses share,
written once.  Light on purpose: the command line reads it for every
``--help`` without importing numpy.  Each tuple is checked against what it
names (the view registry, the simulator's motions) when those load.
"""

VIEWS = ("emission", "local", "dynamic")
CENTRIPETAL_MODELS = ("full", "diagonal")
MOTIONS = ("excite", "still", "cruise", "tumble", "flip")
FRAMES = ("FLU", "FRD")
#: The physical states every layout has, in the filter's order (biases follow).
KINEMATIC = (
    "p_x", "p_y", "p_z", "v_x", "v_y", "v_z", "a_x", "a_y", "a_z",
    "roll", "pitch", "yaw", "w_x", "w_y", "w_z", "alpha_x", "alpha_y", "alpha_z",
)  # fmt: skip

#: Seconds the exact degeneracy condition may take by default: a bundled
#: degenerate layout needs 0.3-0.7 s, so a busy machine still finds it.
CONDITION_SECONDS = 3.0

#: observa check: a σ worse than the baseline's by more than this fraction is a regression.
CHECK_TOLERANCE = 0.10


def near_miss(word, options, cutoff: float = 0.6) -> str | None:
    """The one of ``options`` closest to ``word`` (difflib's ratio at least
    ``cutoff``), or None: the one near-miss rule of every message.

    >>> near_miss("magnetometr", ("gyroscope", "magnetometer"))
    'magnetometer'
    >>> near_miss(3, ("gyroscope",)) is None
    True
    """
    if not isinstance(word, str):
        return None
    import difflib

    hint = difflib.get_close_matches(word, [o for o in options if isinstance(o, str)], n=1, cutoff=cutoff)
    return hint[0] if hint else None


def did_you_mean(word, options, cutoff: float = 0.6, otherwise: str | None = None) -> str:
    """The hint after a name that is not one of ``options``: its near miss,
    else ``otherwise``, by default the options themselves.

    >>> did_you_mean("p_zz", ("p_x", "p_z"))
    "; did you mean 'p_z'?"
    >>> did_you_mean("xyz", ("roll", "pitch"))
    '; one of: roll pitch'
    """
    near = near_miss(word, options, cutoff)
    if near is not None:
        return f"; did you mean {near!r}?"
    return otherwise if otherwise is not None else f"; one of: {' '.join(options)}"
