"""framesim.study: many simulations of one scene (parameter studies, validation suites, training data) on Dask.

A study is a base scene, parameter axes (`--set` keys with their value lists, combined as a product or a zip, or
an explicit list of configurations), and the command to run on each configuration (`run`, `validate`,
`weights`). `Study.run()` submits one Dask task per configuration, to a LocalCluster of one worker per core, to
the cluster of an address (tcp://host:8786) or of a `distributed.Client`, or with client="serial" runs them one
after another in this process; every configuration becomes one row of the table it returns (a pandas DataFrame,
a list of dicts without pandas).

    import framesim.study
    study = framesim.study.Study("examples/cantilever.json", axes={"frames.count": [5, 10, 20],
                                 "elasticity.law": ["linear", "corotational"]}, folder="out/study")
    table = study.run()                      # status, error, DOFs, timings, output folder per configuration

The study writes its rows to FOLDER/table.jsonl as they finish (one JSON object a line) and each run's files to
FOLDER/runs/KEY. Started again on the same folder it skips the configurations already done (status ok, solver
failed, bad input: outcomes a rerun would repeat), found by KEY: a hash of the resolved scene (the base scene
with the configuration's overrides applied, as framesim parses it), the command and the options that change
results. `python -m framesim.study SPEC.json` runs a study described by a file (docs/cli.md, "study").
Design: docs/design/020-studies.md.
"""

import argparse
import difflib
import hashlib
import itertools
import json
import os
import sys
import time
from pathlib import Path

from .study_task import run_task, thread_environment

COMMANDS = {
    "run": ("steps",),
    "validate": ("fem_set", "sweep", "series", "fem_cache", "fem_subdivision", "fem_gauss_points", "fem_coarse"),
    "weights": ("slice_axis", "slice_index", "frame"),
}
# Keys of a configuration that are not --set overrides; the command's option names are not either.
RESERVED = ("name", "scene", "set", "command", "output")
# Options that change where files go, not the numbers: left out of the key.
UNKEYED_OPTIONS = ("fem_cache",)
STATUSES = ("ok", "solver failed", "bad input", "internal error", "interrupted", "worker lost")
DONE = ("ok", "solver failed", "bad input")  # a rerun would give the same outcome: resume skips them
TIMING_COLUMNS = ("seconds", "cpu_seconds", "precompute_seconds", "build_seconds", "step_seconds", "solve_seconds",
                  "fem_step_seconds")
PLACEMENT_COLUMNS = ("output", "worker", "cpu")  # where a configuration ran, not what it gave
SPEC_KEYS = ("scene", "command", "set", "axes", "combine", "configurations", "options", "folder", "threads",
             "isolation", "framesim", "description")
TABLE = "table.jsonl"


class StudyError(ValueError):
    """A study that cannot be set up: a bad spec file, axis, option or scene path (the message names it)."""


def _did_you_mean(word, choices):
    close = difflib.get_close_matches(word, choices, n=1)
    return f" (did you mean {close[0]!r}?)" if close else ""


def set_text(key, value):
    """The `--set KEY=VALUE` text of an override: strings as they are, anything else as compact JSON."""
    text = value if isinstance(value, str) else json.dumps(value, separators=(",", ":"), allow_nan=False)
    return f"{key}={text}"


def _cell(value):
    """A configuration value as a table cell: numbers and strings as they are, sections as compact JSON."""
    return json.dumps(value, separators=(",", ":"), sort_keys=True) if isinstance(value, (dict, list)) else value


def combine_axes(axes, combine="product", where="study"):
    """The configurations (dicts) of parameter axes {key: [values]}: every combination ("product", the first
    axis slowest) or the i-th values together ("zip", axes of equal length)."""
    if not isinstance(axes, dict):
        raise StudyError(f"{where}: axes must be an object of KEY: [values], got {type(axes).__name__}")
    for key, values in axes.items():
        if not isinstance(values, list) or not values:
            raise StudyError(f"{where}: axis {key!r} must be a non-empty list of values, got {values!r}")
    if combine not in ("product", "zip"):
        raise StudyError(f"{where}: combine must be \"product\" or \"zip\", got {combine!r}")
    keys = list(axes)
    if combine == "zip":
        lengths = {k: len(v) for k, v in axes.items()}
        if len(set(lengths.values())) > 1:
            raise StudyError(f"{where}: zip needs axes of equal length, got {lengths}")
        return [dict(zip(keys, values)) for values in zip(*axes.values())]
    return [dict(zip(keys, values)) for values in itertools.product(*axes.values())]


def _is_world(path):
    try:
        return "bodies" in json.loads(Path(path).read_text(encoding="utf-8"))
    except (OSError, ValueError):
        return False


def resolve_scene(scene, overrides):
    """(document, error): the scene as framesim parses it with the overrides applied, or None and the InputError
    message. A world file, or no compiled module, gives the file's JSON with the overrides listed."""
    if not _is_world(scene):
        try:
            import framesim
            return {"scene": framesim.load_scene(scene, list(overrides)).document}, ""
        except ImportError:
            pass
        except ValueError as e:  # framesim.InputError
            return None, str(e)
    try:
        text = json.loads(Path(scene).read_text(encoding="utf-8"))
    except (OSError, ValueError) as e:
        return None, f"{scene}: {e}"
    return {"file": text, "overrides": list(overrides)}, ""


def configuration_key(resolved, command, options):
    """16 hex digits of SHA-256 over the canonical JSON (sorted keys, no spaces) of the resolved scene, the
    command and its result-changing options."""
    keyed = {k: v for k, v in options.items() if k not in UNKEYED_OPTIONS}
    text = json.dumps({"command": command, "resolved": resolved, "options": keyed}, sort_keys=True,
                      separators=(",", ":"), ensure_ascii=False, default=os.fspath)
    return hashlib.sha256(text.encode("utf-8")).hexdigest()[:16]


class Study:
    """A base scene, parameter axes or configurations, and the command to run on each configuration.

    scene: the base scene file (each configuration may name its own with "scene").
    axes: {KEY: [values]}: `--set` keys and their values, combined by `combine` ("product" or "zip").
    configurations: a list of dicts, each a configuration (its keys as axes' keys); with axes too, every
        configuration is combined with every point of the axes. Besides `--set` keys a configuration may hold
        "name" (a label), "scene", "set" (more `KEY=VALUE` overrides), "command", "output" (its folder instead
        of FOLDER/runs/KEY) and the command's options.
    command: "run", "validate" or "weights"; options: the command's options for every configuration (run: steps;
        validate: fem_set, sweep, series, fem_cache, fem_subdivision, fem_gauss_points, fem_coarse; weights:
        slice_axis, slice_index, frame); set: `KEY=VALUE` overrides for every configuration, applied first.
    folder: the study's folder (table.jsonl, runs/). threads: framesim's threads per task (TBB and BLAS; 0: all
        cores, framesim's default).
    isolation: "inline" (the command in the worker's process, through the compiled module) or "subprocess"
        (the framesim executable `framesim`, default $FRAMESIM_CLI or `framesim` on PATH).
    """

    def __init__(self, scene=None, axes=None, configurations=None, command="run", options=None, set=(),
                 combine="product", folder="study", threads=1, isolation="inline", framesim=None, where="study"):
        self.where = where
        if command not in COMMANDS:
            raise StudyError(f"{where}: command must be one of {', '.join(COMMANDS)}, got {command!r}")
        if isolation not in ("inline", "subprocess"):
            raise StudyError(f"{where}: isolation must be \"inline\" or \"subprocess\", got {isolation!r}")
        if not isinstance(threads, int) or isinstance(threads, bool) or threads < 0:
            raise StudyError(f"{where}: threads must be an integer >= 0 (0: all cores), got {threads!r}")
        if isinstance(set, str) or not all(isinstance(s, str) and "=" in s for s in set):
            raise StudyError(f"{where}: set must be a list of \"KEY=VALUE\" texts, got {set!r}")
        self.scene, self.command, self.combine = scene, command, combine
        self.options = dict(options or {})
        self._check_options(self.options, command, f"{where}: options")
        self.set, self.folder, self.threads, self.isolation = list(set), Path(folder), threads, isolation
        self.framesim = framesim or os.environ.get("FRAMESIM_CLI") or "framesim"
        points = combine_axes(axes, combine, where) if axes else [{}]
        if configurations is not None and not isinstance(configurations, list):
            raise StudyError(f"{where}: configurations must be a list of objects, got {type(configurations).__name__}")
        for i, c in enumerate(configurations or []):
            if not isinstance(c, dict):
                raise StudyError(f"{where}: configurations[{i}] must be an object, got {c!r}")
        self.configurations = [dict(c, **p) for c in (configurations or [{}]) for p in points]
        self._tasks = None

    @staticmethod
    def _check_options(options, command, where):
        for name in options:
            if name not in COMMANDS[command]:
                raise StudyError(f"{where}: {name!r} is not an option of {command} (its options: "
                                 f"{', '.join(COMMANDS[command])}){_did_you_mean(name, COMMANDS[command])}")

    def _task(self, i, config):
        """The task dict of configuration i, or its bad-input row when its scene does not resolve."""
        where = f"{self.where}: configuration {i}"
        command = config.get("command", self.command)
        if command not in COMMANDS:
            raise StudyError(f"{where}: command must be one of {', '.join(COMMANDS)}, got {command!r}")
        scene = config.get("scene", self.scene)
        if scene is None:
            raise StudyError(f"{where}: no scene (give the study's scene or the configuration's \"scene\")")
        if not Path(scene).is_file():
            raise StudyError(f"{where}: scene file {str(scene)!r} does not exist")
        extra = config.get("set", [])
        if isinstance(extra, str) or not all(isinstance(s, str) and "=" in s for s in extra):
            raise StudyError(f"{where}: set must be a list of \"KEY=VALUE\" texts, got {extra!r}")
        options = dict(self.options)
        overrides = list(self.set) + list(extra)
        for key, value in config.items():
            if key in RESERVED:
                continue
            if key in COMMANDS[command]:
                options[key] = value
            elif any(key in names for names in COMMANDS.values()):
                raise StudyError(f"{where}: {key!r} is not an option of {command}")
            else:
                overrides.append(set_text(key, value))
        resolved, error = resolve_scene(scene, overrides)
        if resolved is None:
            resolved = {"unresolved": str(Path(scene).resolve()), "overrides": overrides}
        key = configuration_key(resolved, command, options)
        output = config.get("output") or self.folder / "runs" / key
        cells = {k: _cell(v) for k, v in config.items() if k not in ("set", "output")}
        task = {"key": key, "index": i, "name": config.get("name", ""), "config": cells, "command": command,
                "scene": str(Path(scene).resolve()), "overrides": overrides, "options": options,
                "output": str(Path(output).resolve()), "threads": self.threads, "isolation": self.isolation,
                "framesim": self.framesim}
        if error:
            task["row"] = {"key": key, "status": "bad input", "error": error, "exit_code": 2,
                           "output": task["output"]}
        return task

    def tasks(self):
        """The configurations as task dicts (key, command, scene, overrides, options, output, ...), in order; a
        configuration whose scene does not resolve carries its bad-input row under "row"."""
        if self._tasks is None:
            tasks, seen = [], {}
            for i, config in enumerate(self.configurations):
                t = self._task(i, config)
                if t["key"] in seen:
                    raise StudyError(f"{self.where}: configurations {seen[t['key']]} and {i} resolve to the same "
                                     f"scene, command and options (key {t['key']})")
                seen[t["key"]] = i
                tasks.append(t)
            self._tasks = tasks
        return self._tasks

    # The table on disk.

    @property
    def table_file(self):
        return self.folder / TABLE

    def stored_rows(self):
        """The rows of FOLDER/table.jsonl by key (the last row of a key wins; a line cut short by a kill is
        skipped)."""
        rows = {}
        if self.table_file.exists():
            for line in self.table_file.read_text(encoding="utf-8").splitlines():
                try:
                    row = json.loads(line)
                except ValueError:
                    continue
                if isinstance(row, dict) and "key" in row:
                    rows[row["key"]] = row
        return rows

    def _write_row(self, task, row):
        """The row of a task, completed with its configuration, appended to table.jsonl in one write."""
        row = dict(row, name=task["name"], command=task["command"], config=task["config"],
                   finished=time.strftime("%Y-%m-%dT%H:%M:%SZ", time.gmtime()))
        self.folder.mkdir(parents=True, exist_ok=True)
        line = (json.dumps(row, allow_nan=True) + "\n").encode("utf-8")
        with open(self.table_file, "ab+") as f:
            if f.seek(0, os.SEEK_END) > 0:  # a line cut short by a kill stays a line of its own
                f.seek(-1, os.SEEK_END)
                if f.read(1) != b"\n":
                    line = b"\n" + line
            f.write(line)
            f.flush()
            os.fsync(f.fileno())
        return row

    def table(self, rows=None, frame=None):
        """The study's table, one row per configuration in order: configuration columns, then status, error, the
        command's numbers, seconds, output, key, worker. A DataFrame when pandas imports (frame=None) or
        frame=True, else a list of dicts; configurations not run yet have no row."""
        rows = self.stored_rows() if rows is None else rows
        table = []
        for t in self.tasks():
            r = rows.get(t["key"])
            if r is None:
                continue
            entry = dict(t["config"])
            entry.update({k: v for k, v in r.items() if k not in ("config", "name", "command", "finished")})
            if t["name"]:
                entry["name"] = t["name"]
            table.append(entry)
        if frame is False:
            return table
        try:
            import pandas
        except ImportError:
            if frame:
                raise
            return table
        return pandas.DataFrame(table)

    # Running.

    def run(self, client=None, resume=True, progress=True, workers=None, allowed_failures=3, frame=None):
        """Runs every configuration not already done and returns the table (see table()).

        client: None or "local" (a LocalCluster, one worker of `threads` threads per core, or `workers`),
            an address ("tcp://host:8786"), a distributed.Client, or "serial" (one after another, here).
        resume: skip the configurations whose stored row says ok, solver failed or bad input.
        allowed_failures: how many workers may die running one task before its row says "worker lost" (the
            scheduler's distributed.scheduler.allowed-failures, for the LocalCluster made here).
        """
        tasks = self.tasks()
        stored = self.stored_rows() if resume else {}
        rows = {k: r for k, r in stored.items() if r.get("status") in DONE}
        pending = []
        for t in tasks:
            if t["key"] in rows:
                continue
            if "row" in t:
                rows[t["key"]] = self._write_row(t, t["row"])
            else:
                pending.append(t)
        bar = _progress(len(pending), progress)
        try:
            if pending and client == "serial":
                for t in pending:
                    rows[t["key"]] = self._write_row(t, run_task(t))
                    bar.update(1)
            elif pending:
                self._run_dask(pending, rows, client, workers, allowed_failures, bar)
        finally:
            bar.close()
        return self.table(rows, frame)

    def _run_dask(self, pending, rows, client, workers, allowed_failures, bar):
        from distributed import as_completed

        client, owned = connect(client, workers, self.threads, allowed_failures)
        futures = {}
        try:
            for t in pending:
                f = client.submit(run_task, t, key=f"framesim-{t['command']}-{t['key']}", pure=False)
                futures[f] = t
            for f in as_completed(list(futures)):
                t = futures[f]
                try:
                    row = f.result()
                except Exception as e:  # KilledWorker: the task took `allowed_failures` workers down with it
                    status = "worker lost" if type(e).__name__ in ("KilledWorker", "CancelledError") else \
                        "internal error"
                    row = {"key": t["key"], "status": status, "error": f"{type(e).__name__}: {e}",
                           "output": t["output"]}
                rows[t["key"]] = self._write_row(t, row)
                bar.update(1)
        finally:
            client.cancel(list(futures))
            if owned:
                disconnect(client)


def connect(client=None, workers=None, threads=1, allowed_failures=3):
    """(distributed.Client, whether it was made here) for run()'s `client`: None or "local" makes a LocalCluster
    (`workers` processes, default cores / threads, of one task at a time, with the scheduler's allowed-failures
    set), an address connects to that scheduler, a Client is returned as it is. disconnect() closes what was made."""
    import dask
    from distributed import Client, LocalCluster

    if client is None or client == "local":
        import logging

        n = workers or max(1, (os.cpu_count() or 1) // max(threads, 1))
        with dask.config.set({"distributed.scheduler.allowed-failures": allowed_failures}):
            cluster = LocalCluster(n_workers=n, threads_per_worker=1, processes=True, dashboard_address=None,
                                   silence_logs=logging.ERROR, env=thread_environment(threads))
        return Client(cluster), True
    if isinstance(client, (str, os.PathLike)):
        return Client(os.fspath(client)), True
    return client, False


def disconnect(client):
    """Closes a client made by connect() and its LocalCluster, if it made one."""
    cluster = getattr(client, "cluster", None)
    client.close()
    if cluster is not None:
        cluster.close()


class _NoBar:
    def update(self, n):
        pass

    def close(self):
        pass


def _progress(total, enabled):
    """A tqdm progress bar on stderr over `total` configurations (nothing when disabled or without tqdm)."""
    if not enabled or total == 0:
        return _NoBar()
    try:
        from tqdm import tqdm
    except ImportError:
        return _NoBar()
    return tqdm(total=total, desc="study", unit="run", file=sys.stderr, dynamic_ncols=True)


def load_spec(path, folder=None, threads=None, isolation=None, framesim=None):
    """A Study from a spec file (JSON): scene (relative to the file), command, set, axes, combine,
    configurations, options, folder (relative to the working directory), threads, isolation, framesim."""
    path = Path(path)
    try:
        spec = json.loads(path.read_text(encoding="utf-8"))
    except OSError as e:
        raise StudyError(f"{path}: cannot read the study spec: {e.strerror}") from None
    except ValueError as e:
        raise StudyError(f"{path}: not JSON: {e}") from None
    if not isinstance(spec, dict):
        raise StudyError(f"{path}: a study spec is a JSON object, got {type(spec).__name__}")
    for key in spec:
        if key not in SPEC_KEYS:
            raise StudyError(f"{path}: unknown key {key!r}{_did_you_mean(key, SPEC_KEYS)} (allowed: "
                             f"{', '.join(SPEC_KEYS)})")
    base = path.resolve().parent

    def scene_path(p):
        return str(p if Path(p).is_absolute() else base / p)

    configurations = spec.get("configurations")
    if isinstance(configurations, list):
        configurations = [dict(c, scene=scene_path(c["scene"])) if isinstance(c, dict) and "scene" in c else c
                          for c in configurations]
    return Study(scene=scene_path(spec["scene"]) if "scene" in spec else None, axes=spec.get("axes"),
                 configurations=configurations, command=spec.get("command", "run"), options=spec.get("options"),
                 set=spec.get("set", ()), combine=spec.get("combine", "product"),
                 folder=folder or spec.get("folder", path.with_suffix("").name),
                 threads=spec.get("threads", 1) if threads is None else threads, isolation=isolation or spec.get("isolation", "inline"),
                 framesim=framesim or spec.get("framesim"), where=str(path))


def main(argv=None):
    parser = argparse.ArgumentParser(prog="python3 -m framesim.study", description=(
        "Runs a study (a scene, parameter axes, a command) described by SPEC.json, one Dask task per "
        "configuration, and writes its table (FOLDER/table.jsonl, FOLDER/table.csv). docs/cli.md, \"study\"."))
    parser.add_argument("spec", help="the study spec (JSON)")
    parser.add_argument("-o", "--folder", help="the study's folder (default: the spec's \"folder\")")
    parser.add_argument("--scheduler", default="local",
                        help="local (a LocalCluster, the default), serial (here, one after another) or an address")
    parser.add_argument("--workers", type=int, help="workers of the LocalCluster (default: cores / threads)")
    parser.add_argument("--threads", type=int, help="framesim threads per task (default: the spec's, else 1)")
    parser.add_argument("--isolation", choices=("inline", "subprocess"), help="how a task runs framesim")
    parser.add_argument("--framesim", help="the framesim executable (subprocess isolation)")
    parser.add_argument("--no-resume", action="store_true", help="run every configuration again")
    parser.add_argument("--no-progress", action="store_true", help="no progress bar")
    args = parser.parse_args(argv)
    try:
        study = load_spec(args.spec, args.folder, args.threads, args.isolation, args.framesim)
        study.tasks()
    except StudyError as e:
        print(f"framesim.study: error: {e}", file=sys.stderr)
        return 2
    start = time.monotonic()
    try:
        table = study.run(args.scheduler, resume=not args.no_resume, progress=not args.no_progress,
                          workers=args.workers, frame=False)
    except (OSError, TimeoutError) as e:
        print(f"framesim.study: error: cannot reach the Dask scheduler {args.scheduler!r}: {e}", file=sys.stderr)
        return 2
    seconds = time.monotonic() - start
    _write_csv(study.folder / "table.csv", table)
    counts = {s: sum(1 for r in table if r.get("status") == s) for s in STATUSES}
    print(f"framesim.study: {len(table)} configurations in {seconds:.1f} s: " +
          ", ".join(f"{n} {s}" for s, n in counts.items() if n) + f"; table {study.folder / 'table.csv'}")
    for r in table:
        if r.get("status") != "ok":
            print(f"  {r['key']} {r['status']}: {r.get('error', '')}", file=sys.stderr)
    return 0 if counts["ok"] == len(table) else 4


def _write_csv(path, table):
    import csv

    columns = list(dict.fromkeys(k for r in table for k in r))
    path.parent.mkdir(parents=True, exist_ok=True)
    with open(path, "w", newline="", encoding="utf-8") as f:
        w = csv.DictWriter(f, fieldnames=columns)
        w.writeheader()
        for r in table:
            w.writerow({k: ("" if r.get(k) is None else r.get(k)) for k in columns})


if __name__ == "__main__":
    sys.exit(main())
