"""Fuzzing of modkit's compile command: seeded mutants (``mutate``), the sandboxed,
process-isolated checker (``harness``) and the standalone runner (``run_fuzz.py``).

The property checked: a design (or part catalogue) either compiles, or fails with located
messages; never a traceback, a hang, a file outside the output folder, or a partial output.
"""
