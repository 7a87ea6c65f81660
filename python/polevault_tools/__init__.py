"""PoleVault's Python tools: the FMU through fmpy (`fmu`), the reference run and its figures (`reference`), design
studies on Dask (`sweep`, with the worker side in `tasks`), the stiffness study of Fig. 8 (`fig8`) and a local
cluster of separate scheduler and worker processes (`cluster`).

Installed into the project's .venv by scripts/venv.sh (``pip install -e python``); the commands are
polevault-reference, polevault-sweep, polevault-fig8 and polevault-cluster (scripts/*.py call the same mains).
"""

__version__ = "0.1.0"
