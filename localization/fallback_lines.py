"""The wording of the calibration's fall-back line, one template a case.

The calibration code fills them in (``localization/calibration.py``) and a model keeps the
line in English; the window matches it against the same templates to show it in its own
language (``app/calibration_text.py``). Kept apart so that the window's start imports no scipy.
"""

# The line: both posteriors fell back for one reason, or each names its own.
BOTH = "calibration falls back to the paper's posterior: {why}"
ONE = "{name} is the paper's: {why}"
LINES = (BOTH, ONE)

# Why.
TOO_FEW = ("{with_answer} of {problems} held-out map places have another place within the tolerance: too few to "
           "trust a fit (at least {needed} needed)")
NOT_IN_ORDER = ("neighbouring map frames look no more alike than any others (held-out top-1 {top1}, chance {chance}): "
                "{hint}")
AT_BOUND = "the fitted temperature {temperature} is at its bound ({low} to {high})"
RAISES_HERE_ECE = "it would raise the held-out ECE of p_here from {before} to {after}"
RAISES_ECE = "it would raise the held-out ECE from {before} to {after}"
REASONS = (TOO_FEW, NOT_IN_ORDER, AT_BOUND, RAISES_HERE_ECE, RAISES_ECE)

# What to check, in NOT_IN_ORDER.
POSES_HINT = "do the poses belong to these images?"
ORDER_HINT = "are the file names in capture order?"
HINTS = (POSES_HINT, ORDER_HINT)
