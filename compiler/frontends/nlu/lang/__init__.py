"""One subpackage per natural language; each defines ``LANGUAGE`` (see ``language.py``)."""
