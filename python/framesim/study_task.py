"""One configuration of a study (framesim.study): runs a framesim command and returns its table row.

A task is a plain dict (picklable, so it travels to Dask workers): the command (`run`, `validate`, `weights`), the
scene file, its `--set` overrides, the command's options, the output folder, the thread count and the isolation.
`run_task(task)` never raises for a failed simulation: the row's `status` says what happened

    ok               the command succeeded (exit status 0)
    solver failed    a step or solve did not converge (exit status 4); `error` is the failed step's report
    bad input        the scene, an override or an option was rejected (exit status 2); `error` names the key
    internal error   framesim reported a bug (exit status 3), or the subprocess died on a signal
    interrupted      SIGINT or SIGTERM stopped the run (exit status 130, 143)

and the study adds `worker lost` for a task whose worker died more often than the scheduler allows.

Isolation: "inline" runs the command in the worker's own process through the compiled module (the same code as
the CLI, no process start); "subprocess" runs the `framesim` executable, so that a crash costs the task, not the
worker, and the child dies with the worker (PR_SET_PDEATHSIG) instead of writing on after a retry has started.
"""

import ctypes
import json
import os
import resource
import shutil
import signal
import socket
import subprocess
import sys
import time
from pathlib import Path

# Exit status of the framesim commands (docs/cli.md) -> a row's status.
EXIT_STATUS = {0: "ok", 2: "bad input", 3: "internal error", 4: "solver failed", 130: "interrupted",
               143: "interrupted"}

# Threads of the libraries below framesim: one per task unless the task says otherwise.
THREAD_VARIABLES = ("OMP_NUM_THREADS", "OPENBLAS_NUM_THREADS", "MKL_NUM_THREADS")

# The numbers of a run's stats.json and of a single-run validation.json copied into the row.
RUN_NUMBERS = ("frames", "samples", "dofs", "free_dofs", "integration_points")
VALIDATE_NUMBERS = ("frames", "samples", "dofs", "l2_error", "max_error", "tip_error", "energy_error",
                    "precompute_seconds", "build_seconds", "step_seconds")


def thread_environment(threads):
    """The environment variables that limit BLAS and OpenMP to `threads` threads (none for 0: all cores)."""
    return {name: str(threads) for name in THREAD_VARIABLES} if threads > 0 else {}


def _cpu_seconds():
    """CPU seconds (user + system) of this process and of its finished children so far."""
    own, children = resource.getrusage(resource.RUSAGE_SELF), resource.getrusage(resource.RUSAGE_CHILDREN)
    return own.ru_utime + own.ru_stime + children.ru_utime + children.ru_stime


def _cpu():
    """This machine's processor model and core count, e.g. "AMD EPYC 7B13 (2 cores)"."""
    model = ""
    try:
        for line in Path("/proc/cpuinfo").read_text().splitlines():
            if line.startswith("model name"):
                model = line.split(":", 1)[1].strip()
                break
    except OSError:
        pass
    return f"{model or 'unknown processor'} ({os.cpu_count()} cores)"


def _read_json(path):
    try:
        return json.loads(Path(path).read_text(encoding="utf-8"))
    except (OSError, ValueError):
        return None


def _fem_coarse_text(entry):
    """A --fem-coarse value: "LABEL:SET;SET..." as given, or {"label": ..., "set": [...]} joined to it."""
    if isinstance(entry, dict):
        return entry["label"] + ":" + ";".join(entry["set"])
    return str(entry)


def command_line(task):
    """The framesim command line of a task (subprocess isolation), without the executable."""
    o = task["options"]
    cmd = ["-q", "-j", str(task["threads"]), task["command"], task["scene"], "-o", task["output"]]
    for s in task["overrides"]:
        cmd += ["--set", s]
    if task["command"] == "run":
        if o.get("steps") is not None:
            cmd += ["--steps", str(o["steps"])]
    elif task["command"] == "validate":
        for s in o.get("fem_set", ()):
            cmd += ["--fem-set", s]
        for c in o.get("fem_coarse", ()):
            cmd += ["--fem-coarse", _fem_coarse_text(c)]
        for name in ("sweep", "series", "fem_cache", "fem_subdivision", "fem_gauss_points"):
            if o.get(name) is not None:
                cmd += ["--" + name.replace("_", "-"), str(o[name])]
    else:
        for name in ("slice_axis", "slice_index", "frame"):
            if o.get(name) is not None:
                cmd += ["--" + name.replace("_", "-"), str(o[name])]
    return cmd


def _die_with_parent():
    """In the child, before exec: SIGKILL when the worker that started it dies (Linux)."""
    try:
        ctypes.CDLL("libc.so.6", use_errno=True).prctl(1, signal.SIGKILL)  # PR_SET_PDEATHSIG
    except (OSError, AttributeError):
        pass


def _error_line(stderr):
    """The message of a failed CLI call: its last `framesim: ...error: ...` line, else its last line."""
    lines = [line.strip() for line in stderr.splitlines() if line.strip()]
    for line in reversed(lines):
        if "error:" in line:
            return line.split("error:", 1)[1].strip()
    return lines[-1] if lines else ""


def _run_subprocess(task):
    """(exit code, message) of the framesim executable on the task."""
    env = dict(os.environ, **thread_environment(task["threads"]))
    if task["threads"] == 0:  # all cores, as framesim without -j: no limit inherited from the worker either
        for name in THREAD_VARIABLES:
            env.pop(name, None)
    preexec = _die_with_parent if sys.platform.startswith("linux") else None
    try:
        p = subprocess.run([task["framesim"]] + command_line(task), capture_output=True, text=True, env=env,
                           preexec_fn=preexec)
    except OSError as e:
        return 3, f"cannot start {task['framesim']}: {e}"
    if p.returncode < 0:
        return p.returncode, f"framesim died on signal {-p.returncode}"
    return p.returncode, "" if p.returncode == 0 else _error_line(p.stderr)


def _run_inline(task):
    """(exit code, message) of the command run in this process through the compiled module."""
    import framesim
    from framesim import _framesim

    framesim.set_threads(int(task["threads"]))
    o = task["options"]
    scene, out, overrides = task["scene"], task["output"], list(task["overrides"])
    try:
        if task["command"] == "run":
            return int(_framesim._run(scene, out, o.get("steps"), overrides)), ""
        if task["command"] == "validate":
            code = _framesim._validate(scene, out, overrides, list(o.get("fem_set", ())), o.get("sweep"),
                                       o.get("series"), o.get("fem_cache"), int(o.get("fem_subdivision", 1)),
                                       int(o.get("fem_gauss_points", 3)),
                                       [_fem_coarse_text(c) for c in o.get("fem_coarse", ())])
            return int(code), ""
        _framesim._weights(scene, out, str(o.get("slice_axis", "z")), int(o.get("slice_index", -1)),
                           int(o.get("frame", 0)))
        return 0, ""
    except framesim.InputError as e:
        return 2, str(e)
    except framesim.InternalError as e:
        return 3, str(e)
    except Exception as e:  # a failed configuration is a row, never a crashed study
        return 3, f"{type(e).__name__}: {e}"


def _summary_run(out):
    """Numbers of `framesim run`'s stats.json: counts, precompute and solve seconds, final probe displacements."""
    stats = _read_json(Path(out) / "stats.json")
    if not isinstance(stats, dict):
        return {}, ""
    row = {k: stats[k] for k in RUN_NUMBERS if k in stats}
    if isinstance(stats.get("precompute_seconds"), dict):
        row["precompute_seconds"] = sum(stats["precompute_seconds"].values())
    totals = stats.get("totals", {})
    for k in ("steps", "newton_iterations", "solve_seconds"):
        if k in totals:
            row[k] = totals[k]
    for name, u in (stats.get("final_probe_displacements") or {}).items():
        for axis, value in zip("xyz", u):
            row[f"{name}_u{axis}"] = value
    return row, str(stats.get("failure") or "")


def _summary_validate(out):
    """Numbers of validation.json: the FEM's DOFs and step time; the frame run's errors when there is one run,
    else the number of runs, of failed runs and the best L2 error."""
    v = _read_json(Path(out) / "validation.json")
    if not isinstance(v, dict):
        return {}, ""
    fem = v.get("fem") or {}
    row = {"fem_dofs": fem.get("dofs"), "fem_step_seconds": fem.get("step_seconds")}
    failures = [f"FEM: {fem['failure']}"] if fem.get("ok") is False and fem.get("failure") else []
    runs = v.get("runs") or []
    failures += [f"{r.get('label')}: {r['failure']}" for r in runs if not r.get("ok") and r.get("failure")]
    failures += [f"{f.get('label')}: {f['failure']}" for f in v.get("fem_resolutions") or []
                 if not f.get("ok") and f.get("failure")]
    if len(runs) == 1:
        row.update({k: runs[0].get(k) for k in VALIDATE_NUMBERS})
    else:
        errors = [r["l2_error"] for r in runs if r.get("l2_error") is not None]
        row.update({"runs": len(runs), "failed_runs": sum(1 for r in runs if not r.get("ok")),
                    "best_l2_error": min(errors) if errors else None})
    return row, "; ".join(failures)


def _summary_weights(out):
    stats = _read_json(Path(out) / "stats.json")
    if not isinstance(stats, dict):
        return {}, ""
    row = {k: stats[k] for k in ("frames", "voxels") if k in stats}
    seconds = stats.get("seconds") or stats.get("precompute_seconds")
    if isinstance(seconds, dict):
        row["precompute_seconds"] = sum(v for v in seconds.values() if isinstance(v, (int, float)))
    return row, ""


SUMMARIES = {"run": _summary_run, "validate": _summary_validate, "weights": _summary_weights}


def run_task(task):
    """Runs one configuration and returns its row (a dict): key, status, error, exit code, the command's numbers,
    seconds (the task's wall time), cpu_seconds (the CPU time it got, its subprocess's included), output folder, worker (host:pid) and cpu (its processor and cores). The output folder is emptied first, so
    a retried task starts clean."""
    start, cpu = time.monotonic(), _cpu_seconds()
    out = Path(task["output"])
    shutil.rmtree(out, ignore_errors=True)
    out.mkdir(parents=True, exist_ok=True)
    os.environ.update(thread_environment(task["threads"]))
    if task["isolation"] == "subprocess":
        code, message = _run_subprocess(task)
    else:
        code, message = _run_inline(task)
    numbers, failure = SUMMARIES[task["command"]](out)
    status = EXIT_STATUS.get(code, "internal error")
    row = {"key": task["key"], "status": status,
           "error": "" if status == "ok" else (failure or message or f"exit status {code}"),
           "exit_code": code}
    row.update(numbers)
    row.update({"seconds": time.monotonic() - start, "cpu_seconds": _cpu_seconds() - cpu, "output": str(out),
                "worker": f"{socket.gethostname()}:{os.getpid()}", "cpu": _cpu()})
    return row
