"""Sweeps: one scenario, some of its fields varied, every case classified or tracked.

Layers: :mod:`~sccli.sweep.spec` (the sweep file), :mod:`~sccli.sweep.cases` (the cases),
:mod:`~sccli.sweep.work` (one chunk of cases on the batch core :mod:`sccli.batch`),
:mod:`~sccli.sweep.rows` (what is recorded per case), :mod:`~sccli.sweep.engine` (where the
chunks run: this process or Dask), :mod:`~sccli.sweep.checkpoint` (resuming) and
:mod:`~sccli.sweep.changes` (where a one-parameter sweep's results change, located).
Outputs and figures are in :mod:`sccli.report.sweep` and :mod:`sccli.report.figures_sweep`;
the command is :mod:`sccli.cli.sweep`.
"""
