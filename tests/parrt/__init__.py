"""Tests of the parrt package."""
