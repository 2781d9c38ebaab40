"""Sub-commands of the ``shiplab`` command line, one module each.

A module here defines ``add_parser(subparsers)``, which adds its parser and sets
``func(args) -> int`` on it (``parser.set_defaults(func=...)``). Heavy imports go inside ``func``.
"""
