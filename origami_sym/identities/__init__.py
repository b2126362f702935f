"""The identity registry: every identity the paper states or uses, proved per tier."""

from origami_sym.identities.registry import IDENTITIES, Identity, Residuals, identity
from origami_sym.identities.runner import Result, verify

__all__ = ["IDENTITIES", "Identity", "Residuals", "Result", "identity", "verify"]
