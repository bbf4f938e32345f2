"""The two methods compared, by name: kept apart from the pipeline so that naming them
costs no import of scipy or OpenCV (the study app's start)."""

METHODS = ("fabmap", "fabmap-star")
METHOD_LABELS = {"fabmap": "FAB-MAP", "fabmap-star": "FAB-MAP*"}  # as the paper writes them
