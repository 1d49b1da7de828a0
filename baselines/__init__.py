"""Reference policies: the thesis' model-based controllers (chapter 5)."""

from bipeds.baselines.lqr import BalanceGains, balance_gains
from bipeds.baselines.monoped import MonopedReference


def reference_policy(env):
    """The reference policy for a (possibly wrapped) bipeds environment."""
    return MonopedReference.for_env(env)


__all__ = ["BalanceGains", "MonopedReference", "balance_gains", "reference_policy"]
