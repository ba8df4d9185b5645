import sys

from mjship.cli import main

sys.exit(main())
