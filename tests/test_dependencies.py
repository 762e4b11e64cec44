"""The solvers servoqp requires are installed: a missing one must fail CI, not skip."""

from __future__ import annotations

import qpsolvers

REQUIRED_SOLVERS = {"daqp", "proxqp", "osqp", "clarabel"}


def test_required_qp_solvers_are_available():
    missing = REQUIRED_SOLVERS - set(qpsolvers.available_solvers)
    assert not missing, f"qpsolvers cannot find {sorted(missing)}; see pyproject.toml"


def test_pinocchio_has_the_planar_joint():
    import pinocchio as pin

    joint = pin.JointModelPlanar()
    assert (joint.nq, joint.nv) == (4, 3)
