"""``scp classify``: trace the path-induced curve ``eta(q) = 0`` and classify its events.

``trace`` is the predictor-corrector stepper, ``events`` finds and locates events on the
traced pieces, ``stops`` decides why a trace ends, and ``classify`` puts them together into a
:class:`~sccli.curve.classify.ClassifyResult`.
"""
