"""``visilab lessons`` and ``visilab lectures``: the shipped lessons (each a state of both labs with what
to look at) and lectures (lessons in order)."""
from __future__ import annotations


def register(commands) -> None:
    parser = commands.add_parser("lessons", help="list the shipped lessons (open one with the study app)",
                                 description="List the shipped lessons: name, title and what to look at.")
    parser.add_argument("--names", action="store_true", help="only the names, one a line")
    parser.set_defaults(run=run)
    parser = commands.add_parser("lectures", help="list the shipped lectures (give one with visilab gui --lecture)",
                                 description="List the shipped lectures: name, title and each lesson's title.")
    parser.add_argument("--names", action="store_true", help="only the names, one a line")
    parser.set_defaults(run=run_lectures)


def run_lectures(args) -> int:
    from ..lessons import shipped_lectures

    for lecture in shipped_lectures():
        print(lecture.name if args.names else f"{lecture.name}: {lecture.title}")
        if not args.names:
            for step, lesson in enumerate(lecture.lessons, 1):
                print(f"  {step:2d}. {lesson.title}")
    return 0


def run(args) -> int:
    from ..lessons import shipped_lessons

    for lesson in shipped_lessons():
        print(lesson.name if args.names else f"{lesson.name}: {lesson.title}\n    look at: {lesson.look_at}")
    return 0
