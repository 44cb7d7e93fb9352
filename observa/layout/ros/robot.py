"""``--urdf``: the robot's geometry for ``observa ros``, from a URDF or a
xacro file, and the frame each topic's messages are in.

A xacro file (``.xacro``, or a ``<robot>`` that declares the xacro
namespace) is expanded by the ``xacro`` package, as ROS expands it
(its ``${...}`` expressions are xacro's to evaluate; observa evaluates
nothing), then read as observa reads any URDF (:mod:`observa.layout.urdf`:
hardened XML, every problem with its line).  ``$(find pkg)`` needs a ROS
package path, which a design review does not have: it is refused with
what to do instead.

A topic's frame is the ``link`` its table in the noise file names; else, a
link named after the topic's first word (``imu/data`` → ``imu_link``),
said as guessed; else the sensor sits at the base link's origin, as the
node sees data once tf has turned it into ``base_link``.
"""

from __future__ import annotations

import re
from dataclasses import dataclass
from pathlib import Path

from observa.errors import LayoutError


@dataclass(frozen=True)
class Frame:
    """Where a topic's messages are: a link's pose in the base link's frame."""

    topic: str
    link: str
    position: tuple
    rotation: tuple  # degrees, roll pitch yaw, sensor to body
    guessed: bool = False


def read_robot(path: str | Path):
    """The :class:`observa.layout.urdf.Robot` of a URDF or xacro file."""
    from observa.layout.urdf import UrdfProblem, parse_urdf

    source = str(path)
    try:
        raw = Path(path).read_bytes()
    except OSError as exc:
        raise LayoutError([f"{source}: cannot read: {exc.strerror or exc}"]) from None
    if source.endswith(".xacro") or b"ros.org/wiki/xacro" in raw[:4096]:
        raw = expand_xacro(path, raw)
    try:
        return parse_urdf(raw, source)
    except UrdfProblem as exc:
        raise LayoutError([f"{source}: {p}" for p in exc.problems]) from None


def expand_xacro(path, raw: bytes) -> bytes:
    """A xacro file expanded to URDF by the ``xacro`` package (the ``ros`` extra)."""
    import contextlib
    import io

    source = str(path)
    finds = sorted(set(re.findall(rb"\$\(find\s+([A-Za-z0-9_\-]+)\)", raw)))
    if finds:
        names = ", ".join(f.decode() for f in finds)
        raise LayoutError([f"{source}: $(find {finds[0].decode()}) cannot be resolved here (no ROS package path; "
                           f"it names {names}): expand it where ROS is installed, `xacro {Path(source).name} > "
                           "robot.urdf`, and give that file"])  # fmt: skip
    try:
        import xacro
    except ImportError:
        raise LayoutError([f"{source}: a xacro file needs the xacro package: pip install 'observa-sensors[ros]'"]) \
            from None
    with contextlib.redirect_stderr(io.StringIO()) as said:
        try:
            doc = xacro.process_file(source)
        except Exception as exc:  # xacro's own errors, whatever it raises: the file is the problem
            detail = str(exc).strip() or said.getvalue().strip().splitlines()[-1:] or type(exc).__name__
            raise LayoutError([f"{source}: xacro could not expand it: {detail}"]) from None
    return doc.toxml().encode("utf-8")


def topic_frames(topics, robot, base: str, links: dict) -> dict:
    """``{topic: Frame}`` for the topics whose frame is known; ``links``:
    ``{topic: link}`` from the noise file."""
    from observa.layout.urdf import UrdfProblem

    try:
        robot.check_link(base, "base_link_frame")
    except UrdfProblem as exc:
        raise LayoutError([f"{robot.shown}: {exc}"]) from None
    out, problems = {}, []
    for topic in topics:
        link, guessed = links.get(topic), False
        if link is None:
            word = topic.strip("/").split("/")[0]
            candidates = [name for name in robot.links if name in (f"{word}_link", word, f"{word}_frame")]
            if len(candidates) != 1:
                continue
            link, guessed = candidates[0], True
        try:
            position, rotation = robot.pose(link, base)
        except UrdfProblem as exc:
            problems.append(f"{robot.shown}: topic {topic}: {exc}")
            continue
        out[topic] = Frame(topic, link, tuple(position), tuple(rotation), guessed)
    if problems:
        raise LayoutError(problems)
    return out
