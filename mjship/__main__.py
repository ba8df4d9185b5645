import sys

from mjship.cli.main import main

sys.exit(main())
