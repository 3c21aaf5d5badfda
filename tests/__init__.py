"""Test suite of parrt."""
