"""The one colour table of visilab: the study app's panels and the command line's plots
draw the same meaning in the same colour, and the help texts name these colours.

RGB, 0-255.
"""
RIGHT = (26, 150, 65)  # green: an answer within the tolerance (or listed in matches.csv)
WRONG = (215, 25, 28)  # red: an answer that is not
MISSED = (253, 174, 97)  # orange: rejected though it was right (a false negative)
TRUTH = (44, 123, 182)  # blue: where the query really was, the correct places
ROUTE = (150, 150, 150)  # grey: the map traversal's route, context
NEW_PLACE = (160, 160, 160)  # grey: the new place ("not in the map")
THRESHOLD = (255, 80, 80)  # a threshold line (theta_GIST)
KEPT = (26, 150, 65)  # FAB-MAP* keeps the frame
DROPPED = (215, 25, 28)  # FAB-MAP* drops it as a repeat
METHODS = {"fabmap": (230, 159, 0), "fabmap-star": (86, 180, 233)}  # orange and sky blue, both curves and points
PICTURE_BORDER = (255, 255, 255)
# The reliability tab's bars: the paper's posterior, the calibrated one, p(here)
POSTERIORS = {"paper": (230, 97, 1), "calibrated": (150, 150, 150), "here": (44, 123, 182)}


def rgba(colour, alpha: int = 255) -> tuple[int, int, int, int]:
    return (*colour, alpha)


def hex_colour(colour) -> str:
    """``#rrggbb``, for matplotlib."""
    return "#" + "".join(f"{c:02x}" for c in colour)
