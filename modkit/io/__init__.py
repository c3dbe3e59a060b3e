"""Files from strangers and files modkit writes: bounded reading of YAML and JSON, typed and
range-checked fields, numeric options, and output folders modkit owns."""
