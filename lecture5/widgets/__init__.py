"""Widget wiring: builder functions that *return* an ipywidgets widget.

A test can build one, set ``slider.value`` or call ``button.click()``, and read
the figure's artists, all without a browser. One module per simulation topic.
"""

from ._common import figure_image, grading_mode, show

__all__ = ["figure_image", "grading_mode", "show"]
