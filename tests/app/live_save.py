"""Run by test_live_scale: "save picture" while the picture moves at a live scale, as the button does.

Run in an empty folder (the button saves there); prints a JSON line: the size drawn before
the save, whether a file was written at once, and the size of the PNG written."""
import json
import sys
from pathlib import Path

import dearpygui.dearpygui as dpg

from visilab.app import gui
from visilab.app.widgets import fire
from visilab.files import read_png


def main() -> int:
    dpg.create_context()
    app = gui.StudyApp(gui.GuiOptions(labs=("render",), size=(1024, 720), screenshot="unused.png", render_scale=0.5))
    try:
        for _ in range(3):
            app.frame()
        panel = app.render_panel
        drawn = list(panel.lab.size)
        button = next(item for item in dpg.get_all_items()
                      if dpg.get_item_info(item)["type"] == "mvAppItemType::mvButton"
                      and dpg.get_item_configuration(item)["label"] == "save picture")
        fire(button)  # its callback, as Dear PyGui calls it
        written_at_once = bool(list(Path(".").glob("visilab-render-*.png")))
        for _ in range(2):
            app.frame()
        (saved,) = Path(".").glob("visilab-render-*.png")
        print(json.dumps({"drawn": drawn, "saved": list(read_png(saved).shape[1::-1]), "shown": list(panel.layout.picture),
                          "written_at_once": written_at_once, "after": list(panel.lab.size)}))
    finally:
        app.close()
    return 0


if __name__ == "__main__":
    sys.exit(main())
