"""``visilab lessons``: the shipped lessons, each a state of both labs with what to look at."""
from __future__ import annotations


def register(commands) -> None:
    parser = commands.add_parser("lessons", help="list the shipped lessons (open one with the study app)",
                                 description="List the shipped lessons: name, title and what to look at.")
    parser.add_argument("--names", action="store_true", help="only the names, one a line")
    parser.set_defaults(run=run)


def run(args) -> int:
    from ..lessons import shipped_lessons

    for lesson in shipped_lessons():
        print(lesson.name if args.names else f"{lesson.name}: {lesson.title}\n    look at: {lesson.look_at}")
    return 0
