"""Localisation lab: GIST, bag of words, Chow-Liu tree, FAB-MAP and FAB-MAP*."""
