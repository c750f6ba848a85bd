"""ABPL ("A Better Planning Language"): the object-oriented planning language of IkeaBot.

The Python API lives in `abpl.api`; the command line in `abpl.cli` (a module per subcommand).
"""

__version__ = "0.1.0"
