"""The command line: thin typer commands; errors become messages and exit codes only here.

May import: everything.
"""
