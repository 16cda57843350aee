"""sccli: singularity analysis and singularity-consistent tracking for parallel robots.

The package, from the command line down (equation numbers are the paper's). The math modules
(``core/``, ``mechanisms/``, ``curve/``, ``motion/``, ``dynamics/``) never import those three,
do no I/O and print nothing; they return result objects with a status and a message.

``cli/``
    The typer app (``scp``): parses, calls the library, renders; no math.
``report/``
    Rich tables, CSV and JSON writers (``files.py``: atomic writes), figures and animations
    (matplotlib imported inside the plotting functions).
``curve/``
    ``scp classify``: trace the path-induced curve ``eta(q) = 0``, find, locate and classify
    every event.
``motion/``
    ``scp track`` / ``compare``: the closed-loop controller (eq. 19), its integrators and fast
    per-point kernels, the singular points passed, and the resolved-rate / DLS baselines.
``dynamics/``
    ``scp track --dynamics``: a lumped inertial model, the flow's exact accelerations, statics
    and inverse dynamics by virtual work, and a verdict on every singular passage.
``mechanisms/``
    Kinematic models (platform + leg model, or equations).
``core/``
    The core: augmented Jacobian, null space function (eq. 8-9), scale-free measures and
    point classification (section 3) with named tolerances; output-link paths and rotations;
    the locate-and-classify core shared by classify and track; one point (``scp show``) and
    workspace grids (``scp map``).
``spec/``
    YAML -> validated, typed specs; every error names the file and the field.

The library is usable without the command line::

    from sccli.spec import load_scenario
    from sccli.curve.classify import classify

    scenario = load_scenario("five_bar_paper")
    result = classify(scenario.mechanism, scenario.path, scenario.q0)
    [(e.kind, round(e.s, 6), e.chains) for e in result.events]
"""

__version__ = "0.1.0"
