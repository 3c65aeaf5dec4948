"""Joints in SE(3): hinge, circle, ellipse, sphere and ellipsoid joints, eqs. (13)–(23), (29).

Every joint is a :class:`Joint`: ``G(q)`` (eq. 19, with its initial pose ``G0``), the analytic
``dG(q)``, the joint Jacobian ``S(q)`` of eq. (29) in (ω, v) order, ``position(q)``,
``child_axis(q)`` and ``surface_normal(q)``.

- :mod:`.planar`: :class:`HingeJoint` (13), :class:`CircleJoint` (14), :class:`EllipseJoint`
  (15)–(18), the functions :func:`hinge`, :func:`circle`, :func:`ellipse` of those equations
  and the angles of eqs. (16)–(17);
- :mod:`.spatial`: :class:`SphereJoint` (20)–(22), :class:`EllipsoidJoint` (23) with its four
  orientation conventions, and the functions :func:`sphere_rotation_as_printed` (20),
  :func:`sphere` (21)–(22) and :func:`ellipsoid` (23);

Each equation has one public function (``hinge`` ... ``ellipsoid``, the twins of
:mod:`wristlib.symbolic.joints`): it checks its arguments and calls the module's unchecked
kernel, which the joint classes call with the parameters they checked when they were built.
- :mod:`.simbody`: :class:`SimbodyEllipsoidJoint`, the convention of OpenSim and Pinocchio;
- :mod:`.two_axis`: :class:`TwoAxisJoint`, two offset revolute axes (the biomechanical wrist).
"""

from . import planar, simbody, spatial, two_axis
from .base import Joint

# Each module's __all__ lists its public names once; they are all re-exported here.
from .planar import *  # noqa: F403
from .simbody import *  # noqa: F403
from .spatial import *  # noqa: F403
from .two_axis import *  # noqa: F403

__all__ = ["Joint", *planar.__all__, *simbody.__all__, *spatial.__all__, *two_axis.__all__]
