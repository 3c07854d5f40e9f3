"""SIGTERM during a call: a call on the main thread installs ``on_sigterm``
while it runs (when no handler of the user's is set), so that the signal
stops the call and its partial files are removed; the call then restores
the default and raises SIGTERM again, so the process still ends by it."""


class Terminated(BaseException):
    """SIGTERM arrived while a call ran; the call has cleaned up."""


def on_sigterm(signum, frame):
    raise Terminated(signum)
