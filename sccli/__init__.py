"""sccli: singularity analysis and singularity-consistent tracking for parallel robots.

The public API (``sccli.__all__``; see :mod:`sccli.api`)::

    import sccli

    sc = sccli.load_scenario("five_bar_paper")      # a name, a YAML path, or a Scenario
    found = sccli.classify(sc)                      # scp classify: events in the CLI's order
    run = sccli.track(sc, duration=14)              # scp track (paper eq. 19)
    found.to_dict(), run.to_dict()                  # the JSON the CLI prints

The names are loaded on first use, so ``import sccli`` (and ``scp --help``) stays light.

The package, from the command line down (equation numbers are the paper's). The math modules
(``core/``, ``mechanisms/``, ``curve/``, ``motion/``) never import ``cli/``, ``report/`` or
``spec/``, do no I/O and print nothing; they return result objects with a status and a message.

``api/``
    The public API above and its result types (one place for each command's JSON document).
``cli/``
    The typer app (``scp``): parses, calls the API, renders; no math.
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
"""

__version__ = "0.1.0"

__all__ = [
    "Classification",
    "Comparison",
    "Scenario",
    "SpecError",
    "Tracking",
    "__version__",
    "classify",
    "compare",
    "load_scenario",
    "track",
]


def __getattr__(name: str):
    """Load the public API on first use (``import sccli`` imports no numpy)."""
    if name in __all__:
        import sccli.api

        return getattr(sccli.api, name)
    raise AttributeError(f"module 'sccli' has no attribute {name!r}")


def __dir__() -> list[str]:
    return sorted(set(globals()) | set(__all__))
