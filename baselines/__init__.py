"""Reference policies: the thesis' model-based controllers (chapter 5)."""

from bipeds.baselines.biped_balance import DoubleSupportReference, SingleSupportReference
from bipeds.baselines.hopping import HoppingReference
from bipeds.baselines.lqr import BalanceGains, balance_gains
from bipeds.baselines.monoped import MonopedReference
from bipeds.urdf.bodies import record


def reference_policy(env):
    """The reference policy for a (possibly wrapped) bipeds environment:
    the monopeds' landing + LQR and Raibert hopping for their walk,
    incline and stairs, a biped's virtual-leg (both feet) or one-foot LQR
    for drop and balance, the walking state machine for walk, incline
    and stairs, and a spatial body's sagittal and frontal
    LQRs with its 5.6.2 landing in both planes (a spatial monoped's hop:
    Raibert's controller in both planes)."""
    base = env.unwrapped
    if base.body.floating and record(base.params.key).sagittal_twin:
        from bipeds.baselines.sagittal_twin import SagittalTwinReference

        design, make = ("the planar twin's sagittal controller (6.4.1), walking with the frontal stepping of "
                        "5.10-5.11"), SagittalTwinReference.for_env
    elif base.body.floating:
        from bipeds.baselines.spatial_balance import SpatialReference

        design, make = "the sagittal and frontal LQRs on the pinned spatial model (5.11, 6.4)", SpatialReference.for_env
    elif base.task.reference == "hopping":
        design, make = "Raibert's three-part hopping controller (ref [111])", HoppingReference.for_env
    elif not base.params.legs:
        design, make = "the monoped's landing and pinned-foot LQR (5.6.2, 6.1)", MonopedReference.for_env
    elif base.task.reference == "walking":
        from bipeds.baselines.walking import WalkingReference

        design, make = "the walking state machine (5.7)", WalkingReference.for_env
    else:
        single = base.task.name == "balance" and base.task.support == "single"
        design = "the one-foot LQR (5.9, 6.2)" if single else "the virtual-leg landing and LQR (6.2.1)"
        policy = SingleSupportReference if single else DoubleSupportReference

        def make(env):
            return policy(base.params, base.observation_names, base.torque_joint_names, base.body.torque_limits,
                          base.dt)
    try:
        return make(env)
    except ValueError as error:
        raise ValueError(f"reference_policy: {design} has no design for {base.params.name} with these "
                         f"parameters: {error}") from None


__all__ = ["BalanceGains", "DoubleSupportReference", "HoppingReference", "MonopedReference", "SingleSupportReference",
           "balance_gains", "reference_policy"]
