"""Sensor poses from a URDF: the fixed joints between a layout's base link and
a sensor's link, composed into a position (metres) and a mounting rotation
(degrees, sensor frame to body frame).

URDF's ``<origin xyz=".." rpy=".."/>`` of a joint places the child link's
frame in the parent's: ``p_parent = Rz(yaw) Ry(pitch) Rx(roll) p_child +
xyz``, rpy in radians, fixed-axis roll, pitch, yaw, which is observa's Z-Y-X
convention (SPEC section 1).  A chain composes from the base link down, so
the result maps the sensor link's frame into the base link's: the body frame.

The file is parsed by the standard library's SAX parser hardened by
``defusedxml``: an entity declaration (the billion-laughs file) or an
external reference is refused before anything is expanded or fetched.  SAX
rather than ElementTree, because its locator gives each element's line, and
a message can point at ``robot.urdf line 14: joint 'pan'``.

>>> robot = parse_urdf(b'''<robot name="r"><link name="base"/><link name="imu"/>
... <joint name="j" type="fixed"><parent link="base"/><child link="imu"/>
... <origin xyz="0.1 0 0.2" rpy="0 0 1.5707963267948966"/></joint></robot>''', "r.urdf")
>>> robot.pose("imu", "base")
((0.1, 0.0, 0.2), (0.0, 0.0, 90.0))
"""

from __future__ import annotations

import io
import math
from dataclasses import dataclass
from pathlib import Path
from xml.sax.handler import ContentHandler

import numpy as np

from observa.vocabulary import did_you_mean

#: Larger than any URDF (meshes live in files of their own); past it the
#: file is refused before it is parsed.
MAX_BYTES = 16 * 2**20
#: Poses are rounded to this many decimals (metres, degrees): float noise
#: from composing rotations (89.99999999999999) would otherwise break the
#: exact zeros a quarter turn gives (observa.model.kinematics).
DECIMALS = 10


class UrdfProblem(ValueError):
    """What is wrong with a URDF or with a link asked of it, in words the
    layout reader prefixes with the layout file and the key: one problem a
    line, every one the file has."""

    def __init__(self, *problems: str):
        self.problems = list(problems)
        super().__init__("\n".join(self.problems))


@dataclass(frozen=True)
class Joint:
    """A ``<joint>``: its parent and child links, its ``<origin>`` as written."""

    name: str
    type: str
    parent: str
    child: str
    line: int
    xyz: str = "0 0 0"
    rpy: str = "0 0 0"


@dataclass(frozen=True)
class Robot:
    """A URDF's links and joints, with the lines they are on."""

    shown: str  # the file as the layout names it
    links: dict  # name -> line
    parents: dict  # child link -> the Joint that holds it

    def at(self, line: int) -> str:
        return f"{self.shown} line {line}"

    def check_link(self, name: str, what: str) -> None:
        """Refuse a link the file does not have, with the near miss."""
        if name in self.links:
            return
        extra = did_you_mean(name, self.links, 0.6, f"; links: {', '.join(self.links)}")
        raise UrdfProblem(f"{what} {name!r} is not a link of {self.shown}{extra}")

    def chain(self, link: str, base: str) -> list:
        """The joints from ``base`` down to ``link``, base first; every one must be fixed."""
        self.check_link(link, "link")
        joints, seen = [], {link}
        here = link
        while here != base:
            joint = self.parents.get(here)
            if joint is None:
                raise UrdfProblem(f"link {link!r} is not below base_link {base!r} in {self.shown}: its chain of "
                                  f"joints ends at the root link {here!r}")  # fmt: skip
            if joint.type != "fixed":
                raise UrdfProblem(f"link {link!r} hangs from base_link {base!r} through joint {joint.name!r} "
                                  f"({self.at(joint.line)}), which is {joint.type}, not fixed: a sensor's mounting "
                                  "pose must not move")  # fmt: skip
            if joint.parent in seen:
                raise UrdfProblem(f"joint {joint.name!r} ({self.at(joint.line)}) closes a loop of links")
            seen.add(joint.parent)
            joints.append(joint)
            here = joint.parent
        return joints[::-1]

    def pose(self, link: str, base: str) -> tuple:
        """``(position m, rotation deg)`` of ``link``'s frame in ``base``'s."""
        from observa.model.kinematics import rotation_zyx_rad, zyx_from_matrix

        R, p = np.eye(3), np.zeros(3)
        for joint in self.chain(link, base):
            xyz = self.triple(joint, "xyz")
            rpy = self.triple(joint, "rpy")  # Z-Y-X, radians: URDF's rpy is SPEC's rotation
            # p_base = R (R_j p_child + xyz_j) + p: the child's frame placed in the base's
            p = p + R @ np.array(xyz)
            R = R @ rotation_zyx_rad(*rpy)
        return tuple(_clean(v) for v in p), tuple(_clean(v) for v in zyx_from_matrix(R))

    def triple(self, joint: Joint, attribute: str) -> tuple:
        text = getattr(joint, attribute)
        try:
            values = tuple(float(v) for v in text.split())
        except ValueError:
            values = ()
        if len(values) != 3 or not all(math.isfinite(v) for v in values):
            unit = "metres" if attribute == "xyz" else "radians"
            raise UrdfProblem(f"joint {joint.name!r} ({self.at(joint.line)}): origin {attribute}={text!r}: "
                              f"expected 3 finite numbers ({unit})")  # fmt: skip
        return values


def read_urdf(path: Path, shown: str) -> Robot:
    """The URDF at ``path`` (named ``shown`` in messages)."""
    try:
        size = path.stat().st_size
        if size > MAX_BYTES:
            raise UrdfProblem(f"{shown}: {size / 2**20:.0f} MB; a URDF takes at most {MAX_BYTES // 2**20} MB")
        raw = path.read_bytes()
    except IsADirectoryError:
        raise UrdfProblem(f"{shown}: is a directory, not a URDF file") from None
    except FileNotFoundError:
        raise UrdfProblem(f"{shown}: no such file ({path}; a relative urdf is read from the layout's folder)") from None
    except OSError as exc:
        raise UrdfProblem(f"{shown}: cannot read: {exc.strerror or exc}") from None
    return parse_urdf(raw, shown)


def parse_urdf(raw: bytes, shown: str) -> Robot:
    """A URDF's text as a :class:`Robot`; every structural problem at once.

    >>> parse_urdf(b'<robot><link name="a"/>', "r.urdf")
    Traceback (most recent call last):
    ...
    observa.layout.urdf.UrdfProblem: r.urdf line 1, column 24: XML syntax error: no element found
    """
    import xml.sax

    import defusedxml
    import defusedxml.sax

    handler = _Handler(shown)
    try:
        defusedxml.sax.parse(io.BytesIO(raw), handler, forbid_dtd=False, forbid_entities=True, forbid_external=True)
    except xml.sax.SAXParseException as exc:
        where = f"{shown} line {exc.getLineNumber()}, column {exc.getColumnNumber() + 1}"
        raise UrdfProblem(f"{where}: XML syntax error: {exc.getMessage()}") from None
    except defusedxml.EntitiesForbidden as exc:
        raise UrdfProblem(f"{shown} line {handler.line()}: declares the entity {exc.name!r}; refused, never expanded "
                          "(entity expansion is how a billion-laughs file turns 1 KB into gigabytes)") from None
    except defusedxml.DefusedXmlException as exc:  # an external reference: never fetched
        raise UrdfProblem(f"{shown} line {handler.line()}: refers outside the file ({exc}); refused") from None
    if handler.problems:
        raise UrdfProblem(*handler.problems)
    return Robot(shown, handler.links, handler.parents)


class _Handler(ContentHandler):
    """SAX events into links and joints.  Only what a pose needs is read:
    ``<link name>``, and a ``<joint>``'s type, parent, child and origin."""

    def __init__(self, shown: str):
        super().__init__()
        self.shown = shown
        self.stack: list[str] = []
        self.links: dict = {}
        self.parents: dict = {}
        self.problems: list[str] = []
        self.joint: dict | None = None
        self.locator = None

    def setDocumentLocator(self, locator):
        self.locator = locator

    def line(self) -> int:
        return self.locator.getLineNumber() if self.locator else 0

    def fail(self, message: str) -> None:
        self.problems.append(f"{self.shown} line {self.line()}: {message}")

    def startElement(self, name, attrs):
        depth = len(self.stack)
        self.stack.append(name)
        if name.startswith("xacro:"):
            if not any("xacro" in p for p in self.problems):
                self.fail(f"<{name}> is xacro, not URDF: expand it first (xacro robot.urdf.xacro > robot.urdf)")
            return
        if depth == 0:
            if name != "robot":
                self.fail(f"the root element is <{name}>; a URDF's is <robot>")
            return
        if depth == 1 and name == "link":
            link = attrs.get("name")
            if not link:
                self.fail("a <link> without a name")
            elif link in self.links:
                self.fail(f"link {link!r} is defined twice (also line {self.links[link]})")
            else:
                self.links[link] = self.line()
        elif depth == 1 and name == "joint":
            self.joint = {"name": attrs.get("name", ""), "type": attrs.get("type", ""), "line": self.line()}
        elif depth == 2 and self.joint is not None and self.stack[1] == "joint":
            if name in ("parent", "child"):
                self.joint[name] = attrs.get("link", "")
            elif name == "origin":
                self.joint["xyz"] = attrs.get("xyz", "0 0 0")
                self.joint["rpy"] = attrs.get("rpy", "0 0 0")

    def endElement(self, name):
        self.stack.pop()
        if name == "joint" and len(self.stack) == 1 and self.joint is not None:
            self.add_joint(self.joint)
            self.joint = None

    def add_joint(self, j: dict) -> None:
        where = f"{self.shown} line {j['line']}"
        missing = [key for key in ("name", "type", "parent", "child") if not j.get(key)]
        if missing:
            what = {"name": "a name", "type": "a type", "parent": "<parent link>", "child": "<child link>"}
            self.problems.append(f"{where}: joint {j.get('name') or ''!r} has no {', '.join(what[m] for m in missing)}")
            return
        joint = Joint(j["name"], j["type"], j["parent"], j["child"], j["line"], j.get("xyz", "0 0 0"),
                      j.get("rpy", "0 0 0"))  # fmt: skip
        if joint.child in self.parents:
            other = self.parents[joint.child]
            self.problems.append(f"{where}: joint {joint.name!r} gives link {joint.child!r} a second parent "
                                 f"(also joint {other.name!r}, line {other.line}); a URDF is a tree")  # fmt: skip
            return
        self.parents[joint.child] = joint


def _clean(value: float) -> float:
    return float(round(value, DECIMALS)) + 0.0  # "+ 0.0": no -0.0 in a printed layout
