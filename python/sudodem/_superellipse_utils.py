"""SudoDEM2D's ``sudodem._superellipse_utils`` (2D superellipses): the module of
:mod:`sudodem.dim2._superellipse_utils` (bodies for the 2D scene ``sudodem.dim2.O``)."""
from .dim2._superellipse_utils import *  # noqa: F401,F403
from .dim2._superellipse_utils import __all__  # noqa: F401
