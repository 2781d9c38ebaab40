"""``python -m shiplab`` runs the command line."""

import sys

from shiplab.cli import main

sys.exit(main())
