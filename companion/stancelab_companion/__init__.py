"""stancelab companion: the foot in 3-D in a browser, from stancelab's results documents.

Run `python -m stancelab_companion RESULTS.json|TRIAL [...] [--port N]`; see companion/README.md.
"""

from .document import FORMAT, VERSION, Results, ResultsFileError, load_results, parse_results

__all__ = ["FORMAT", "VERSION", "Results", "ResultsFileError", "load_results", "parse_results"]
