"""Layer physics: what flows, what closes the equations, what bounds the flow, and the
dimensionless problem with its effects. Imports granulex.core only."""
