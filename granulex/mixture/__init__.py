"""The mixture pack: binary mixtures of spheres (thesis §3.2); see granulex.mixture.pack."""
