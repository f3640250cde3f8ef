import sys

from singingbot.cli import main

sys.exit(main())
