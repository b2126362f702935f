"""Kinematics: the exact and numeric mechanism of Appendix A and the interval."""
