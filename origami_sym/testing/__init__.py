"""Helpers for tests and notebooks (numeric reference tiers); not used on the proof path."""
