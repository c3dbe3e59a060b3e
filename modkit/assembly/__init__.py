"""Assembly: the design posed into links and joints, its inertias and meshes, and the
limb/sensor map derived from its geometry. Knows no simulator."""
