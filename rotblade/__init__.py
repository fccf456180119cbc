"""rotblade: natural frequencies of rotating blades."""
__version__ = "0.1.0"
