"""Bounds on what the feature extractor is asked for, kept apart from it so that the command
line names them without importing OpenCV (every command's start)."""

MAX_FEATURES = 100_000  # keypoints an image: OpenCV takes an int32, and no image has more worth keeping
MAX_SIDE = 16384  # pixels: an image is at most 2^26 pixels (visilab.files.MAX_IMAGE_PIXELS)
