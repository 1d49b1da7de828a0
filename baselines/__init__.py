"""Reference policies: the thesis' model-based controllers (chapter 5)."""

from bipeds.baselines.biped_balance import DoubleSupportReference, SingleSupportReference
from bipeds.baselines.lqr import BalanceGains, balance_gains
from bipeds.baselines.monoped import MonopedReference


def reference_policy(env):
    """The reference policy for a (possibly wrapped) bipeds environment:
    the monopeds' landing + LQR, a biped's virtual-leg (both feet) or
    one-foot LQR for drop and balance, and the walking state machine for
    walk, incline and stairs."""
    base = env.unwrapped
    if not base.params.legs:
        return MonopedReference.for_env(env)
    if base.task.reference == "walking":
        from bipeds.baselines.walking import WalkingReference

        return WalkingReference.for_env(env)
    single = base.task.name == "balance" and base.task.support == "single"
    policy = SingleSupportReference if single else DoubleSupportReference
    return policy(base.params, base.observation_names, base.torque_joint_names, base.body.torque_limits, base.dt)


__all__ = ["BalanceGains", "DoubleSupportReference", "MonopedReference", "SingleSupportReference",
           "balance_gains", "reference_policy"]
