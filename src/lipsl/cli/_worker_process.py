"""Entry point of a worker process: ``python -P -m lipsl.cli._worker_process SOCKET``.

It takes the socket's lock first (:func:`lipsl.cli._worker.take_lock`) and only then loads
lipsl and serves (:func:`lipsl.cli._serve.serve`): a second worker started for the same
socket, while the first is still warming up, exits at once without loading numpy or numba.
"""

from __future__ import annotations

import sys

from ._worker import take_lock


def main(path: str) -> int:
    """Serve on the socket ``path`` unless another worker holds its lock; exit status 0."""
    lock = take_lock(path)
    if lock is None:
        return 0
    from ._serve import serve  # after the lock, so that a second worker never loads lipsl

    return serve(path, lock)


if __name__ == "__main__":
    sys.exit(main(sys.argv[1]))
