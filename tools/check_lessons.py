"""Check the FAB-MAP lesson's claim against the cached built-in default study: on its
query, one method answers right (and accepted at the lesson's theta_FABMAP), the other not.

The test suite cannot: the full library takes minutes to render and train. Run after
``visilab train`` (no arguments) has built it:  python tools/check_lessons.py
"""
from __future__ import annotations

import sys

from visilab.app.lessons import load_lesson
from visilab.localization.study import ensure_default_study

TOLERANCE = 0.4  # metres, the lab's default


def main() -> int:
    lesson = load_lesson("fabmap-vs-fabmap-star")
    query, theta = lesson.localize.query, lesson.localize.theta_fabmap
    study, _ = ensure_default_study()
    right = {}
    for method in study.methods:
        correct, _ = study.correctness(method, TOLERANCE)
        answer = study.localizations(method)[query]
        right[method] = bool(correct[query]) and answer.probability >= theta
        print(f"{method}: query {study.queries.names[query]} -> {answer.best_name}, p = {answer.probability:.3f}, "
              f"{'right' if right[method] else 'wrong or rejected'}")
    if len(set(right.values())) == 1:
        print(f"{lesson.name}: the methods do not differ on query {query}", file=sys.stderr)
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
