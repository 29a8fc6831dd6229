"""`python -m farsa.recover FILE [OUT]`: rewrite a torn MCAP file as a valid, indexed one (farsa.runs.recover)."""

import sys

from .runs.recover import main

if __name__ == "__main__":
    sys.exit(main())
