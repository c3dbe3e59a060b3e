"""The part catalogue: kit part types with their bodies, shapes, ports, servo and contact data,
read from parts/*.yaml, and the printed central bodies built to order from a family and its
arguments, ``printed_ring(ports=6)`` (:mod:`modkit.catalogue.printed`)."""
