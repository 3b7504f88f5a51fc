"""``python -m kinsolve``: the same as the ``kinsolve`` command."""
from .cli import main

main()
