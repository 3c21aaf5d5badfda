"""Diagnose: from the mismatch between simulation and recordings to missing physics."""
