"""`phri-demo gui`: one case, live, in PyBullet's window.

controls (keys, buttons), live (the person's script, written while it runs), display (can a
window open here?), window (the view and its texts), session (the loop over the case).
"""
from demo.gui.display import GuiUnavailable, check_display
from demo.gui.session import GuiConfig, run_gui

__all__ = ["GuiConfig", "GuiUnavailable", "check_display", "run_gui"]
