import sys

from mrca_explore.cli import main

sys.exit(main())
