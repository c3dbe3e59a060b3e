"""modkit's version, on its own so that every layer can name it without importing the others."""

__version__ = "0.1.0"
