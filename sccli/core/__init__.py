"""The mathematical core, shared by every command.

``sc`` holds the augmented Jacobian, the null space function (eq. 8-9), the scale-free
measures and the point classification (section 3) with named tolerances; ``platform`` the
platform singularities (``D_p phi`` losing rank: measure, direction, class); ``paths`` the
output-link paths ``gamma(s)``; ``rotations`` rotation vectors; ``locate`` the
locate-and-classify core used by ``curve`` and ``motion``; ``point`` everything about one
point (``scp show``); ``workspace`` grids over the workspace (``scp map``); ``text`` the one
vector formatter of messages.
"""
