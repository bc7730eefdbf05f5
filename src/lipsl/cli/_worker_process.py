"""Entry point of a worker process (:func:`lipsl.cli._worker.launch` starts it).

It takes the socket's lock first (:func:`lipsl.cli._worker.take_lock`) and only then loads
lipsl and serves (:func:`lipsl.cli._serve.serve`): a second worker started for the same
socket, while the first is still warming up, exits at once without loading numpy or numba.
"""

from __future__ import annotations

from ._worker import take_lock

__all__ = ["main"]


def main(path: str) -> int:
    """Serve on the socket ``path`` unless another worker holds its lock; exit status 0."""
    lock = take_lock(path)
    if lock is None:
        return 0
    from ._serve import serve  # after the lock, so that a second worker never loads lipsl

    return serve(path, lock)
