"""What every command reads from its arguments: the design a name or file gives, the member of
its family that ``--set`` picks, the robot compiled with the chosen catalogue, the run folder."""

from __future__ import annotations

from pathlib import Path

from modkit.shipped import resolve_design


def family_settings(args) -> dict[str, str]:
    """The ``--set NAME=VALUE`` of the command line, name -> value as typed; DesignError for one
    that is not NAME=VALUE."""
    from modkit.design.family import settings_from_arguments

    return settings_from_arguments(args.settings)


def named_design(arg: str, settings: dict[str, str]):
    """The design a command-line argument names (a file or a shipped design's name): the member
    of its family that ``settings`` pick."""
    from modkit.design.dsl import load_design

    return load_design(resolve_design(arg), settings)


def compiled_robot(args):
    """The design named on the command line (the member ``--set`` picks), compiled with the
    chosen catalogue."""
    from modkit.catalogue.parts import load_catalogue
    from modkit.export.compiler import compile_design

    return compile_design(named_design(args.design, family_settings(args)), load_catalogue(args.catalogue))


def parameters_text(design) -> str:
    """A family member's parameter values for a line of output: ``legs=6, leg=leg``."""
    return ", ".join(f"{name}={value}" for name, value in design.parameters)


def run_folder(args, compiled) -> Path:
    """Where a walk or run writes: ``-o DIR``, else ``runs/<name>``."""
    return Path(args.output or Path("runs") / compiled.name)
