"""Layer apps: the command line, sweeps, the benchmark and the thesis figures. Imported by
nothing below it."""
