"""State and parameter symbols of the emission view, and its state groups.

Emission-view states (SPEC section 3) are the seed page's *feature states*:
quantities in which every reading is linear once the sensor parameters are
fixed.  They come in groups; a sensor brings whole groups.
"""

from __future__ import annotations

AXES = ("x", "y", "z")

#: Emission state groups in canonical column order.  ``products`` depends on
#: the centripetal model: ``full`` keeps all six products w_i*w_j, the seed's
#: ``diagonal`` model only the squares.  ``u`` is the body-frame velocity
#: ``R^T v`` (a DVL's), ``p_xy`` the world horizontal position (a GNSS
#: fix's), which joins ``p_z`` so that the three read ``p_x p_y p_z``.  A
#: layout's columns hold only the groups its sensors bring, so a group added
#: here changes no column of a layout that does not use it.
GROUPS = {
    "a": ("a_x", "a_y", "a_z"),
    "alpha": ("alpha_x", "alpha_y", "alpha_z"),
    "products": ("w_xx", "w_yy", "w_zz", "w_xy", "w_xz", "w_yz"),
    "R": tuple(f"R{i}{j}" for i in (1, 2, 3) for j in (1, 2, 3)),
    "w": ("w_x", "w_y", "w_z"),
    "u": ("u_x", "u_y", "u_z"),
    "p_xy": ("p_x", "p_y"),
    "p_z": ("p_z",),
}
GROUP_ORDER = tuple(GROUPS)
from observa.vocabulary import CENTRIPETAL_MODELS  # noqa: E402,F401


def group_states(group: str, centripetal: str) -> tuple:
    """States of a group under a centripetal model."""
    states = GROUPS[group]
    if group == "products" and centripetal == "diagonal":
        return states[:3]
    return states


def bias_owner(state: str, sensors: dict):
    """The sensor (from ``{name: sensor}``) a bias state belongs to:
    ``b_<name>`` (a scalar kind's) or ``b_<name>_<axis>``; ``None`` if none."""
    name = state[2:]
    if name in sensors:
        return sensors[name]
    stem, _, axis = name.rpartition("_")
    owner = sensors.get(stem)
    # x, y, z, or a row of the kind's own (an orientation's yaw)
    return owner if owner is not None and (axis in AXES or axis in getattr(owner, "axes", ())) else None


def bias_state(sensor: str, axis: str) -> str:
    """Name of a per-axis bias state: ``b_<sensor>_<axis>`` (scalar: ``b_<sensor>``)."""
    return f"b_{sensor}_{axis}" if axis else f"b_{sensor}"


#: Parameter groups a kind can ask for, and their generator names in order.
PARAMS = {
    "position": ("P_x", "P_y", "P_z"),  # the sensor's point, body frame
    "rotation": tuple(f"M{i}{j}" for i in (1, 2, 3) for j in (1, 2, 3)),  # mounting
    "gravity": ("G",),  # signed gravity s*g
    "field": ("F_x", "F_y", "F_z"),  # world magnetic field
}
LOCAL_BIAS = ("b_x", "b_y", "b_z")


class Sym:
    """A sympy polynomial ring over the integers holding every state and parameter.

    Sensor models are derived in this ring (``sympy.polys.rings``): the
    kinematics are polynomial, and ring arithmetic is two orders of magnitude
    faster than general sympy expressions, which keeps ``observa rank`` near
    the cost of importing sympy.  Made on first use so that parsing a layout
    never imports sympy.
    """

    _cache: dict = {}

    @classmethod
    def get(cls) -> dict:
        """``{name: generator}`` plus vector and matrix groups as nested lists."""
        if not cls._cache:
            from sympy.polys.domains import ZZ
            from sympy.polys.rings import ring

            names = [n for g in GROUP_ORDER for n in GROUPS[g]]
            names += list(LOCAL_BIAS) + [n for g in PARAMS.values() for n in g]
            poly_ring, *gens = ring(",".join(names), ZZ)
            c = cls._cache
            c.update(zip(names, gens))
            c["ring"] = poly_ring
            c["names"] = tuple(names)
            vec = lambda *n: [c[k] for k in n]  # noqa: E731
            c["a"] = vec(*GROUPS["a"])
            c["alpha"] = vec(*GROUPS["alpha"])
            c["w"] = vec(*GROUPS["w"])
            c["u"] = vec(*GROUPS["u"])
            c["p"] = vec(*GROUPS["p_xy"], *GROUPS["p_z"])
            c["R"] = [vec(*GROUPS["R"][3 * i : 3 * i + 3]) for i in range(3)]
            c["position"] = vec(*PARAMS["position"])
            c["rotation"] = [vec(*PARAMS["rotation"][3 * i : 3 * i + 3]) for i in range(3)]
            c["gravity"] = c["G"]
            c["field"] = vec(*PARAMS["field"])
            c["bias"] = vec(*LOCAL_BIAS)
        return cls._cache
