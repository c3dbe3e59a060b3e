"""What users look at: figures, gait diagrams, the walk video."""
