"""``python -m planetherm`` = the ``planetherm`` command."""
import sys

from planetherm.cli import main

sys.exit(main())
