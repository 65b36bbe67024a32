"""Helpers shared by the tests (tests/ is on pytest's pythonpath: `from helpers.meshes import box_mesh`).

- commands: the repository root, its command lines (`python -m solver`, `snakemake`) and
  `reject` (a refusal in-process: exit 2, one line, nothing written);
- cases: validated cases through the real config path;
- outlines: independent geometry checks of ice.nc outlines with shapely;
- meshes: closed prism and box meshes and STL, OBJ and PLY writers;
- synthetic_runs: run.nc and ice.nc datasets with analytic answers;
- slurm_cluster: a throw-away single-node SLURM cluster.
- shipmmg_inputs: the project's MMG ship fed to shipmmg, its force terms, motion equations
  and turns.
"""
