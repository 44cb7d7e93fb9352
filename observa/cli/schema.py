"""``observa schema``: the JSON Schema of a command's ``--json`` output."""

from __future__ import annotations

import click

from observa.cli.commands import Command

from observa.cli.options import UsageError


@click.command()
@click.argument("command", required=False)
@click.option("--list", "list_", is_flag=True, help="The commands that have a schema, one a line.")
def schema(command: str | None, list_: bool) -> int:
    """The JSON Schema (draft 2020-12) of COMMAND's --json output.

    \b
    Examples:
        observa schema rank
        observa schema --list
    """
    import sys

    from observa.cli.commands import schema as load_schema
    from observa.cli.commands import schema_names

    COMMANDS = schema_names()

    if list_:
        if command:
            raise UsageError("--list takes no COMMAND")
        sys.stdout.write("".join(f"{name}\n" for name in COMMANDS))
        return 0
    if not command:
        raise UsageError("which command? e.g. observa schema rank (observa schema --list names them)")
    if command not in COMMANDS:
        from observa.vocabulary import did_you_mean

        extra = did_you_mean(command, COMMANDS, 0.5, f"; commands: {', '.join(COMMANDS)}")
        raise UsageError(f"no schema for {command!r}{extra}")
    from observa.render.terminal import print_json

    print_json(load_schema(command))
    return 0


SPEC = Command(schema, None, layout=False)
