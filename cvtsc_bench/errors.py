"""The one exception type users see: a clear, one-line message about bad input."""


class CvtscError(Exception):
    """A problem with the user's input (file, option, controller), reported in one line."""
