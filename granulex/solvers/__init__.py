"""Layer solvers: Newton, pseudo-transient and parameter continuation, diagnosis and Richardson
estimates, driving any model through granulex.models.base.DiscreteModel. Imports
granulex.core, granulex.physics and granulex.models only."""
