"""The part catalogue: kit part types with their bodies, shapes, ports, servo and contact data,
read from parts/*.yaml."""
