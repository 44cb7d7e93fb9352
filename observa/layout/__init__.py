"""Layouts: the value objects a layout file becomes, and the reader that
checks a file into them.

>>> from observa.layout import layout_from_dict
>>> layout_from_dict({"sensors": [{"type": "gyroscope"}]}).sensors[0].name
'gyroscope1'
"""

from observa.layout.reading import layout_from_dict, load_layout
from observa.layout.values import Envelope, Layout, Mounting, Requirements, Sensor, symbol_value

__all__ = ["Envelope", "Layout", "Mounting", "Requirements", "Sensor", "layout_from_dict", "load_layout", "symbol_value"]
