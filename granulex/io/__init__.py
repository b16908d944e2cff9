"""Layer io: scenes (with units) in, solutions out. The only layer that reads pint
quantities; physics packs take part through the registry only."""
