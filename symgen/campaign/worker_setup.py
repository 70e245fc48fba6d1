"""Set-up of the local cluster's worker processes (a Dask preload: each worker process
imports it and calls dask_setup as it starts; symgen.campaign.engine).

A terminal's Ctrl-C reaches the whole process group: each local worker printed its
KeyboardInterrupt traceback (some 60 lines) before the campaign's one line. The workers
ignore SIGINT; the campaign process gets it, closes the cluster and its workers with it. A
scheduler's workers of one's own (`--scheduler`) are left as they are."""
from __future__ import annotations

import signal
import threading


def dask_setup(worker) -> None:   # noqa: ARG001 - Dask's preload interface
    if threading.current_thread() is threading.main_thread():
        signal.signal(signal.SIGINT, signal.SIG_IGN)
