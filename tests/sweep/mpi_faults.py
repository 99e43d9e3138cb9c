"""Helpers of the fault tests under mpirun: start a command, kill one rank (or the process) once a
store holds enough finished runs, and snapshot what the store held at the kill."""
import os
import signal
import sqlite3
import subprocess
import time

FINISHED = "('ok','max_strain','max_steps','max_time','timeout','unstable','error')"
MPI_ENV = dict(os.environ, OMPI_MCA_btl_vader_single_copy_mechanism="none", OMPI_MCA_rmaps_base_oversubscribe="1")


def finished_runs(db):
    """{run_id: (finished_at, session)} of the finished runs in db (empty while it cannot be read)."""
    try:
        con = sqlite3.connect(f"file:{db}?mode=ro", uri=True, timeout=5)
        rows = con.execute(f"SELECT run_id, finished_at, session FROM runs WHERE status IN {FINISHED}").fetchall()
        con.close()
        return {r: (f, s) for r, f, s in rows}
    except sqlite3.Error:
        return {}


def rank_pid(marker, rank):
    """The pid of the process of MPI rank `rank` whose command line contains `marker`."""
    for p in os.listdir("/proc"):
        if not p.isdigit():
            continue
        try:
            cmd = open(f"/proc/{p}/cmdline", "rb").read().replace(b"\0", b" ").decode()
            env = open(f"/proc/{p}/environ", "rb").read().split(b"\0")
        except OSError:
            continue
        if marker in cmd and f"OMPI_COMM_WORLD_RANK={rank}".encode() in env:
            return int(p)
    return None


def kill_when(cmd, db, after, target=None, env=None, timeout=120):
    """Runs cmd; once db holds `after` finished runs, SIGKILLs `target()` (a pid; default the
    process itself). Returns (returncode, stderr, the finished runs stored when it ended, the pid
    killed)."""
    proc = subprocess.Popen(cmd, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True, env=env)
    deadline = time.time() + timeout
    killed = None
    while time.time() < deadline and proc.poll() is None:
        time.sleep(0.01)
        if os.path.exists(db) and len(finished_runs(db)) >= after:
            pid = target() if target else proc.pid
            if pid:
                os.kill(pid, signal.SIGKILL)
                killed = pid
                break
    _, err = proc.communicate(timeout=timeout)
    wait_gone(db, deadline)
    return proc.returncode, err, finished_runs(db), killed


def wait_gone(marker, deadline):
    """Waits (to `deadline`, a time.time()) until no process's command line contains `marker`: mpirun
    can return while a rank it signalled is still exiting, holding the store's writer lock."""
    while time.time() < deadline:
        alive = False
        for p in os.listdir("/proc"):
            if not p.isdigit() or int(p) == os.getpid():
                continue
            try:
                cmd = open(f"/proc/{p}/cmdline", "rb").read().replace(b"\0", b" ").decode()
            except OSError:
                continue
            alive = alive or marker in cmd
        if not alive:
            return
        time.sleep(0.05)
