"""Motor torques along a tracked path: lumped inertial model, statics, inverse dynamics, verdicts.

Sign convention, stated once for the package
--------------------------------------------
``tau_i`` is the torque the motor of chain ``i`` applies to its arm, positive in the sense
of increasing ``theta_i`` (counter-clockwise about the motor axis for a planar arm,
right-handed about the axis ``u_i`` for a spatial arm); for a prismatic leg it is the
force along the leg, positive when it pushes the leg longer. The external wrench ``w`` is
applied to the platform, in the coordinates of the twist (force, then moment about the
platform origin, world frame).

With the constraints ``phi(p, theta) = 0``, every motion the mechanism allows satisfies
``A pdot + B thetadot = 0`` with ``A = D_p phi`` and ``B = D_theta phi``. For massless
links in equilibrium the power of all applied efforts vanishes on each such motion,
``tau . thetadot + w . pdot = 0``, so ``(w, tau)`` is orthogonal to the null space of
``[A  B]`` and hence in the row space: ``w = -A^T lambda``, ``tau = -B^T lambda`` for
chain multipliers ``lambda`` (the constraint force of chain ``i`` on the platform is
``-lambda_i dphi_i/dP_i``). So the holding torques are::

    A^T lambda = -w,        tau = -B^T lambda.

With inertia (d'Alembert) ``w`` becomes the net platform wrench ``w_ext + w_gravity -
w_inertial`` and each arm adds its own ``I_i thetaddot_i - tau_gravity,i``
(:mod:`sccli.dynamics.torques`).

Modules: :mod:`~sccli.dynamics.model` (the lumped inertial model, energies, wrenches),
:mod:`~sccli.dynamics.rates` (exact time derivatives of the Jacobians and of the SC flow,
hence the accelerations), :mod:`~sccli.dynamics.torques` (statics and inverse dynamics along
a tracked run), :mod:`~sccli.dynamics.verdict` (what every singular passage demands).
"""
