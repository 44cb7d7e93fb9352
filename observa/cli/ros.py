"""``observa ros``: a robot_localization parameter file, node by node: what
each filter can and cannot estimate, and how well; ``observa ros import``
writes a node as a layout, ``observa ros export`` a layout as a node."""

from __future__ import annotations

import click

from observa.cli.commands import Command
from observa.cli.options import UsageError, emit, flagged, json_option
from observa.report.ros import ros_json

DEFAULT = "analyze"


class _FileOrCommand(click.Group):
    """``observa ros FILE ...`` runs the analysis; ``observa ros import|export ...`` the others."""

    def resolve_command(self, ctx, args):
        if args and args[0] in self.commands and args[0] != DEFAULT:
            return super().resolve_command(ctx, args)
        return DEFAULT, self.commands[DEFAULT], args

    def format_usage(self, ctx, formatter):
        formatter.write("Usage: observa ros FILE [--node NAME] [--urdf F] [--noise F] [--duration S]\n"
                        "       observa ros import FILE [--node NAME] [-o LAYOUT.toml]\n"
                        "       observa ros export LAYOUT [-o FILE.yaml]\n")  # fmt: skip

    def list_commands(self, ctx):
        return [c for c in super().list_commands(ctx) if c != DEFAULT]


class _Analysis(click.Command):
    """The default command: its usage is the group's (``observa ros FILE``)."""

    def format_usage(self, ctx, formatter):
        formatter.write("Usage: observa ros FILE [OPTIONS]\n")


@click.group(cls=_FileOrCommand, context_settings={"ignore_unknown_options": True, "allow_interspersed_args": False})
def ros() -> None:
    """What each robot_localization filter node of a parameter file can and
    cannot estimate, and how well: each of its 15 variables bounded, learnt
    only with motion, drifting (how fast) or fixed by two_d_mode, with
    robot_localization's own rules as warnings at their line.

    \b
    Examples:
        observa ros layouts/ros/dual_ekf.yaml --duration 10
        observa ros layouts/ros/dual_ekf.yaml --node ekf_filter_node_map --json
        observa ros import layouts/ros/husky.yaml -o husky.toml
        observa ros export layouts/robosub.toml
    """


_urdf_option = click.option("--urdf", "urdf", default=None, metavar="F", help="The robot's URDF or xacro: each "
                            "topic's frame from it (the noise file's link, or a link named after the topic).")


def _noise_option(without: str):
    """``--noise``, saying what becomes of a topic it does not give (``without``)."""
    return click.option("--noise", "noise_path", default=None, metavar="F", help="A TOML of topic -> σ (and link) for "
                        f"what the messages carry; without it {without}.")  # fmt: skip


@ros.command(DEFAULT, cls=_Analysis, hidden=True)
@click.argument("file", type=click.Path(dir_okay=True, path_type=str))
@click.option("--node", default=None, help="The one filter node to analyse (by default every one in FILE).")
@_urdf_option
@_noise_option("each kind's default is assumed, and said")
@click.option("--duration", type=click.FloatRange(min=0, min_open=True), default=60.0, show_default=True,
              help="Seconds of simulated motion the σ are taken after.")
@click.option("--seed", type=int, default=0, show_default=True, help="Seed of the motion and operating point.")
@json_option
def analyze(file: str, node: str | None, urdf: str | None, noise_path: str | None, duration: float, seed: int,
            as_json: bool) -> int:  # fmt: skip
    """Analyse every filter node of FILE (or --node NAME)."""
    from observa.analysis.ros import analyze_ros
    from observa.errors import InputError
    from observa.render.ros import render_ros

    config, noise, links = load(file, urdf, noise_path)
    try:
        report = analyze_ros(config, node, duration, noise, links, seed)
    except InputError as exc:
        if exc.about == "run":  # the node's frequency times --duration: named by the option the user can change
            raise UsageError(f"--duration {duration:g} at the node's frequency: {exc}") from None
        if exc.about in ("node", "duration"):  # the only inputs that are this command's options
            raise flagged(exc, node if exc.about == "node" else f"{duration:g}") from None
        raise UsageError(str(exc)) from None
    return emit(report, as_json, "ros", render_ros)


@ros.command("import")
@click.argument("file", type=click.Path(dir_okay=True, path_type=str))
@click.option("--node", default=None, help="The filter node to write (needed when FILE has several).")
@_urdf_option
@_noise_option("each kind's default, said in a comment")
@click.option("-o", "--output", default=None, metavar="LAYOUT.toml", help="Write the layout there (default: stdout).")
def import_(file: str, node: str | None, urdf: str | None, noise_path: str | None, output: str | None) -> int:
    """Write a filter node of FILE as an observa layout, each table with a
    comment citing the lines it comes from; every command then takes it.

    \b
    Example:
        observa ros import layouts/ros/dual_ekf.yaml --node ekf_filter_node_map
    """
    from observa.layout import layout_from_dict
    from observa.layout.ros.importing import layout_text
    from observa.layout.ros.mapping import plan

    config, noise, links = load(file, urdf, noise_path)
    names = [n.name for n in config.nodes]
    if node is None and len(names) > 1:
        raise UsageError(f"{file} has {len(names)} filter nodes: give --node (one of: {' '.join(names)})")
    try:
        chosen = config.node(node) if node else config.nodes[0]
    except KeyError:
        from observa.vocabulary import did_you_mean

        raise UsageError(f"--node {node}: no filter node of that name in {file}{did_you_mean(node, names)}") from None
    p = plan(chosen, noise, links)
    if not p.parts:
        raise UsageError(f"{file}: {chosen.name} fuses nothing its inputs carry: no layout to write")
    layout_from_dict(p.table, chosen.name)  # what is written reads back
    _write(layout_text(chosen, p, file), output)
    return 0


@ros.command("export")
@click.argument("layout", type=click.Path(dir_okay=True, path_type=str))
@click.option("--node", default="ekf_filter_node", show_default=True, help="The node's name in the file written.")
@click.option("-o", "--output", default=None, metavar="FILE.yaml", help="Write the parameters there (default: stdout).")
def export(layout: str, node: str, output: str | None) -> int:
    """Write LAYOUT as robot_localization parameters (ROS 2) whose inputs fuse
    exactly what each sensor can give, with a comment on every flag.

    \b
    Example:
        observa ros export layouts/robosub.toml
    """
    from observa.cli.options import load_checked
    from observa.layout.ros.exporting import export_text

    _write(export_text(load_checked(layout), node), output)
    return 0


def _write(text: str, output: str | None) -> None:
    import sys

    if output is None:
        sys.stdout.write(text)
        return
    from pathlib import Path

    try:
        Path(output).write_text(text, encoding="utf-8")
    except OSError as exc:
        raise UsageError(f"-o {output}: cannot write: {exc.strerror or exc}") from None
    sys.stderr.write(f"observa: written to {output}\n")


def load(file: str, urdf: str | None, noise_path: str | None):
    """``(config, {topic: {"sigma": {variable: σ}, "rate", "correlation_time", "link"}},
    {topic: (position, rotation)})``."""
    from observa.layout.ros import read_ros
    from observa.layout.ros.noise import read_noise

    config = read_ros(file)
    noise = read_noise(noise_path) if noise_path else {}
    links = {}
    if urdf:
        from observa.layout.ros.robot import read_robot, topic_frames

        robot = read_robot(urdf)
        named = {topic: entry["link"] for topic, entry in noise.items() if entry["link"]}
        topics = {i.topic for n in config.nodes for i in n.inputs}
        for base in sorted({n.base_link for n in config.nodes}):
            frames = topic_frames(sorted(topics), robot, base, named)
            links.update({t: (f.position, f.rotation) for t, f in frames.items()})
    elif any(entry["link"] for entry in noise.values()):
        raise UsageError(f"--noise {noise_path}: it names links; give the robot's --urdf too")
    return config, noise, links


SPEC = Command(
    ros,
    ros_json,
    contract=("nodes", "skipped"),
    examples=(("layouts/ros/dual_ekf.yaml", "--duration", "2"),),
    values={"--node": "ekf_filter_node_map", "--duration": "2", "--seed": "1", "--urdf": "{tmp}/robot.urdf",
            "--noise": "{tmp}/noise.toml"},
    layout=False,
)
