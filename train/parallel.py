"""Jobs in parallel: worker processes on this machine, or Ray tasks on a cluster.

Results come back in the jobs' order and do not depend on where they ran: every episode is seeded,
and each job builds its own environment (one PyBullet client per process).
"""

from __future__ import annotations

import multiprocessing
import sys

from tqdm import tqdm


def run_jobs(function, jobs: list, workers: int = 1, ray: str | None = None, desc: str = "",
             progress: bool = True) -> list:
    """``[function(job) for job in jobs]`` in ``workers`` processes, or as Ray tasks on the cluster at
    ``ray`` (``"auto"``: the one this machine has joined, or the Ray instance this process started); one
    progress bar (with its ETA), on a terminal only."""
    bar = {"desc": desc, "total": len(jobs), "disable": not (progress and sys.stderr.isatty())}
    if ray is not None:
        return _on_ray(function, jobs, ray, bar)
    if workers <= 1 or len(jobs) <= 1:
        return [function(job) for job in tqdm(jobs, **bar)]
    with multiprocessing.get_context("spawn").Pool(min(workers, len(jobs)), initializer=_quiet_worker) as pool:
        results = list(tqdm(pool.imap(function, jobs), **bar))
        pool.close()  # the workers exit on their own, releasing what they hold (terminated, their
        pool.join()   # semaphores were reported leaked at shutdown)
        return results


def _quiet_worker() -> None:
    """A worker imports PyBullet with its build banner (written by its C code on stderr) sent to /dev/null."""
    from bipeds.console import import_pybullet_quietly

    import_pybullet_quietly()


def _on_ray(function, jobs: list, address: str, bar: dict) -> list:
    try:
        import ray
    except ImportError:
        raise RuntimeError("--ray needs Ray: pip install -e \".[ray]\"") from None
    if not ray.is_initialized():
        ray.init(address=address, log_to_driver=False)
    task = ray.remote(function)
    pending = [task.remote(job) for job in jobs]
    return [ray.get(ref) for ref in tqdm(pending, **bar)]
