"""Layer models: discrete models of the balance equations (granulex.models.base defines the
contract every model meets). Imports granulex.core and granulex.physics only."""
