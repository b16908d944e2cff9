"""The DEM bridge to LAMMPS (the ``dem`` extra): a channel scene as a LAMMPS granular shear cell
(setup), its run with progress and block sampling (run), the reduction to the Solution's
columns, wall stresses and a steadiness check (reduce), the comparison with a continuum
solution (compare), the validation campaign and its tables (campaign, validation), and the
``granulex dem`` / ``granulex compare`` commands (cli). No DEM of our own: LAMMPS integrates."""
