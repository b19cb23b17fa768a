"""Run the gmpc command line: ``python -m gmpc``."""

from .cli import main

if __name__ == "__main__":
    main()
