"""motovert: vertical dynamics of motorcycles from linear graphs, with python-control."""

__version__ = "0.1.0"
