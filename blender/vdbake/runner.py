"""Running vdbake as a subprocess. No bpy here: the reader thread must never touch Blender
data, so everything it learns goes into a queue that the main thread drains (a modal timer in
the UI, a plain loop in background mode)."""

import json
import os
import queue
import shutil
import signal
import subprocess
import threading
import time

# The add-on requires a vdbake with the same major.minor as itself.
REQUIRED_VERSION = (0, 1)


class VdbakeError(Exception):
    """A problem to show the user as one line (missing executable, a recipe error)."""


def find_executable(preference=""):
    """The vdbake to run: the preference when set, else $VDBAKE, else PATH, else the build of
    the repository this add-on was loaded from (blender/vdbake -> build/vdbake)."""
    if preference:
        return os.path.abspath(os.path.expanduser(preference))
    env = os.environ.get("VDBAKE")
    if env:
        return env
    on_path = shutil.which("vdbake")
    if on_path:
        return on_path
    repo_build = os.path.normpath(os.path.join(os.path.dirname(__file__), "..", "..", "build", "vdbake"))
    return repo_build


_version_cache = {}


def check_executable(path):
    """Returns 'vdbake X.Y.Z' or raises VdbakeError saying what is wrong with `path`."""
    if not path or not os.path.exists(path):
        raise VdbakeError("vdbake executable not found: %s (set it in the add-on preferences)" % (path or "(empty)"))
    if not os.path.isfile(path) or not os.access(path, os.X_OK):
        raise VdbakeError("vdbake executable is not executable: %s" % path)
    key = (path, os.path.getmtime(path))
    if key not in _version_cache:
        try:
            out = subprocess.run([path, "--version"], capture_output=True, text=True, timeout=10)
        except (OSError, subprocess.TimeoutExpired) as e:
            raise VdbakeError("cannot run %s --version: %s" % (path, e))
        _version_cache[key] = out.stdout.strip() if out.returncode == 0 else ""
    text = _version_cache[key]
    parts = text.split()
    if len(parts) != 2 or parts[0] != "vdbake":
        raise VdbakeError("%s does not look like vdbake (--version printed %r)" % (path, text))
    try:
        have = tuple(int(p) for p in parts[1].split(".")[:2])
    except ValueError:
        raise VdbakeError("%s: cannot read the version %r" % (path, parts[1]))
    if have != REQUIRED_VERSION:
        raise VdbakeError("%s is %s; this add-on needs vdbake %d.%d.x" % (path, parts[1], *REQUIRED_VERSION))
    return text


def run_json(exe, args, stdin_text=None):
    """Runs a vdbake command that prints one JSON document; raises VdbakeError with its stderr."""
    proc = subprocess.run([exe] + args, input=stdin_text, capture_output=True, text=True)
    if proc.returncode != 0:
        raise VdbakeError(first_error(proc.stderr) or "vdbake %s failed (exit %d)" % (args[0], proc.returncode))
    return json.loads(proc.stdout)


def run_text(exe, args, stdin_text=None):
    proc = subprocess.run([exe] + args, input=stdin_text, capture_output=True, text=True)
    if proc.returncode != 0:
        raise VdbakeError(first_error(proc.stderr) or "vdbake %s failed (exit %d)" % (args[0], proc.returncode))
    return proc.stdout


def first_error(stderr):
    for line in stderr.splitlines():
        if line.startswith("error: "):
            return line[len("error: "):]
    lines = [l for l in stderr.splitlines() if l.strip()]
    return lines[-1] if lines else ""


class BakeJob:
    """One `vdbake bake --progress json` run. start() returns at once; events() drains what the
    reader thread parsed; done is set once the process exited and both pipes are read. Each
    event carries "received": time.monotonic() when the reader thread read it (the main thread
    may see it much later: a software-rendered redraw blocks Blender's timers), and
    started_at / exited_at say when the process was started and when it had exited."""

    def __init__(self, exe, args, stdin_text=None):
        self.cmd = [exe, "bake"] + args + ["--progress", "json"]
        self.stdin_text = stdin_text
        self.queue = queue.Queue()
        self.proc = None
        self.returncode = None
        self.stderr = ""
        self.cancelled = False
        self.done = threading.Event()
        self.started_at = None
        self.exited_at = None

    def start(self):
        self.started_at = time.monotonic()
        self.proc = subprocess.Popen(self.cmd, stdin=subprocess.PIPE if self.stdin_text is not None else subprocess.DEVNULL,
                                     stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, bufsize=1)
        self._stderr_thread = threading.Thread(target=self._read_stderr, daemon=True)
        self._stderr_thread.start()
        threading.Thread(target=self._read_stdout, daemon=True).start()
        if self.stdin_text is not None:
            threading.Thread(target=self._write_stdin, daemon=True).start()
        return self

    def _write_stdin(self):
        try:
            self.proc.stdin.write(self.stdin_text)
            self.proc.stdin.close()
        except (BrokenPipeError, OSError):
            pass  # vdbake exited early (a usage error); its stderr says why

    def _read_stderr(self):
        self.stderr = self.proc.stderr.read()

    def _read_stdout(self):
        for line in self.proc.stdout:
            line = line.strip()
            if not line:
                continue
            try:
                event = json.loads(line)
            except ValueError:
                event = {"event": "text", "message": line}
            event["received"] = time.monotonic()
            self.queue.put(event)
        self.returncode = self.proc.wait()
        self.exited_at = time.monotonic()
        self._stderr_thread.join()
        self.done.set()

    def events(self):
        out = []
        while True:
            try:
                out.append(self.queue.get_nowait())
            except queue.Empty:
                return out

    def cancel(self):
        """SIGTERM: vdbake removes its temporary files and exits; no partial file is left."""
        if self.proc and self.proc.poll() is None:
            self.cancelled = True
            self.proc.send_signal(signal.SIGTERM)

    def wait(self, timeout=None):
        self.done.wait(timeout)
        return self.done.is_set()

    def error_message(self):
        """The one line to show when the bake failed."""
        if self.cancelled:
            return "cancelled"
        msg = first_error(self.stderr)
        return msg or "vdbake exited with status %s" % self.returncode
