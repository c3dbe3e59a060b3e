"""Runs of many walks: experiments, the walk/run pipeline and its report, the paper's reproduction."""
