"""The command line: one module per command, each a small function that
gathers its arguments, calls one analysis function and hands the result to
one renderer (:mod:`observa.render`) or to its JSON builder; each declares
itself once, as the ``SPEC`` of its module (:mod:`observa.cli.commands`).
Heavy imports (numpy, sympy, rich) happen inside the commands so that
``--help`` and ``--version`` stay fast; the options they share are in
:mod:`observa.cli.options`.

Exit codes: 0 success, 1 a check or verification did not hold, 2 bad input
or usage (message on stderr, no traceback unless ``--debug``); anything else
is a bug.
"""

from __future__ import annotations

import sys

import click

from observa import __version__
from observa.cli.commands import CommandGroup

EXIT_BUG = 70  # EX_SOFTWARE: anything we did not mean to raise


@click.group(cls=CommandGroup, context_settings={"help_option_names": ["-h", "--help"]})
@click.version_option(__version__, prog_name="observa")
@click.option("--debug", is_flag=True, help="Show a traceback on errors.")
def cli(debug: bool) -> None:
    """What a sensor layout can and cannot know, before you build it.

    \b
    Example:
        observa rank layouts/robosub.toml
    """


def usage_message(exc: click.ClickException) -> str:
    """A click error as observa's ``observa: error: ...`` line, then click's
    hint (``Try 'observa rank --help' for help.``) when it has a command.

    >>> usage_message(click.ClickException("No such file"))
    'observa: error: No such file\\n'
    """
    message = f"observa: error: {exc.format_message()}\n"
    ctx = getattr(exc, "ctx", None)
    if isinstance(exc, click.UsageError) and ctx is not None and ctx.command.get_help_option(ctx) is not None:
        names = ctx.help_option_names
        message += f"Try '{ctx.command_path} {'--help' if '--help' in names else names[0]}' for help.\n"
    return message


def main(argv: list[str] | None = None) -> None:
    """Entry point: run the CLI and map every outcome to an exit code."""
    from observa.errors import ObservaError

    args = sys.argv[1:] if argv is None else list(argv)
    # --debug is taken anywhere before "--" (after the command too, where one reaches for it)
    end = args.index("--") if "--" in args else len(args)
    debug = "--debug" in args[:end]
    if debug:
        args = [a for a in args[:end] if a != "--debug"] + args[end:]
    try:
        code = cli.main(args=args, prog_name="observa", standalone_mode=False)
    except click.exceptions.Exit as exc:
        code = exc.exit_code
    except click.exceptions.NoArgsIsHelpError as exc:  # `observa` alone: the help, as click gives it
        sys.stderr.write(exc.format_message() + "\n")
        code = 2
    except click.ClickException as exc:  # click's own usage errors, in observa's words and exit code
        sys.stderr.write(usage_message(exc))
        code = 2
    except click.exceptions.Abort:
        sys.stderr.write("observa: aborted\n")
        code = 1
    except ObservaError as exc:
        if debug:  # the traceback, and still the exit code of bad input
            import traceback

            traceback.print_exc()
        from observa.render.terminal import error

        error(str(exc))
        code = 2
    except KeyboardInterrupt:
        code = 130
    except Exception as exc:  # a bug: say so plainly, keep the traceback for --debug
        if debug:
            import traceback

            traceback.print_exc()
        sys.stderr.write(
            f"observa: internal error ({type(exc).__name__}: {exc}); this is a bug, "
            "run again with --debug for the traceback\n"
        )
        code = EXIT_BUG
    sys.exit(code or 0)
