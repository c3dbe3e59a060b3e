import sys

from modkit.cli import program

sys.exit(program())
