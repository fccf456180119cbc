import sys

from rotblade.cli import main

sys.exit(main())
