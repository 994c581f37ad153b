"""The subcommands of the ``pathfmu`` command line, one module each (see :mod:`pathfmu.cli` for
what a module must define; :func:`pathfmu.cli.commands` finds them all)."""
