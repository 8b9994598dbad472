"""Modified IT&E: Intelligent Trial and Error with a path-aware fitness, on a MuJoCo hexapod."""

__version__ = "0.1.0"
