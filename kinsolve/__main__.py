"""``python -m kinsolve``: the same as the ``kinsolve`` command."""
from .cli.commands import main

main()
