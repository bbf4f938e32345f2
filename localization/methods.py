"""The two methods compared, by name: kept apart from the pipeline so that naming them
costs no import of scipy or OpenCV (the study app's start)."""
from .choices import METHODS, Method

__all__ = ["METHODS", "METHOD_LABELS"]

METHOD_LABELS = {Method.FABMAP: "FAB-MAP", Method.FABMAP_STAR: "FAB-MAP*"}  # as the paper writes them
