"""Exact arithmetic: Q(s) rational functions and towers of quadratic extensions."""
