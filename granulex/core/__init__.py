"""Layer core: errors, units, scene tables, the plug-in registry and complex-step-safe
numerics. Imports nothing of granulex."""
