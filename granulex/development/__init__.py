"""Flow development (thesis Chapter 5): the physics pack of the streamwise model.

See granulex.development.pack and docs/development.md.
"""
