"""Subcommands of the ``denavit`` CLI, one module each (see ``denavit.cli``)."""
