"""``python -m shiplab`` runs the command line."""

import sys

from shiplab.commands.cli import main

sys.exit(main())
