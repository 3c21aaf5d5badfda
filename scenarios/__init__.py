"""Scenarios: the scenario schema and loader, the end-to-end pipeline and the command line."""
