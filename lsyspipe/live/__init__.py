"""``lsyspipe serve``: a live page that redraws a spec each time its file is saved
(:mod:`lsyspipe.live.views`: what it shows; :mod:`lsyspipe.live.app`: the server)."""

__all__ = ["INSTALL"]

#: What to do where the live page's server is not installed.
INSTALL = "the live page needs its server, an optional extra: pip install 'lsyspipe[serve]'"
