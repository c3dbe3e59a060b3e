"""The design: a graph of part instances joined port to port, written in YAML or built in Python."""
