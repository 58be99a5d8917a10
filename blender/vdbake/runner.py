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

    def start(self, standby=None):
        """Runs the bake in `standby` (a Standby of the same executable, see below) when given,
        else in a process started now."""
        self.started_at = time.monotonic()
        self.proc = standby.hand_over(self.cmd[1:], self.stdin_text) if standby is not None else None
        self.via_standby = self.proc is not None
        if self.proc is None:
            self.proc = subprocess.Popen(self.cmd, stdin=subprocess.PIPE if self.stdin_text is not None else subprocess.DEVNULL,
                                         stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, bufsize=1)
            if self.stdin_text is not None:
                threading.Thread(target=_write_and_close, args=(self.proc, self.stdin_text), daemon=True).start()
        self._stderr_thread = threading.Thread(target=self._read_stderr, daemon=True)
        self._stderr_thread.start()
        threading.Thread(target=self._read_stdout, daemon=True).start()
        return self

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


def _write_and_close(proc, text):
    try:
        proc.stdin.write(text)
        proc.stdin.close()
    except (BrokenPipeError, OSError):
        pass  # vdbake exited early (a usage error); its stderr says why


def executable_key(exe):
    try:
        st = os.stat(exe)
        return (exe, st.st_mtime_ns, st.st_ino)
    except OSError:
        return None


class Standby:
    """One `vdbake --standby` started ahead of need: its libraries loaded and its static
    initialisation done (about 80 ms of CPU, most of it the dynamic loader binding Debian's
    libopenvdb), it waits for one command line on stdin. A live preview hands its bake to it
    (hand_over) instead of starting a process then, which takes vdbake's start-up and the
    process spawn from Blender's large address space off the path from the edit to the volume.
    Closing its stdin unused makes it exit 0."""

    def __init__(self, exe):
        self.exe = exe
        self.key = executable_key(exe)
        self.proc = subprocess.Popen([exe, "--standby"], stdin=subprocess.PIPE, stdout=subprocess.PIPE,
                                     stderr=subprocess.PIPE, text=True, bufsize=1)

    def fits(self, exe):
        """Still waiting, and `exe` is the very file it was started from (not rebuilt since)."""
        return self.proc.poll() is None and self.exe == exe and self.key == executable_key(exe)

    def hand_over(self, args, stdin_text=None):
        """Sends `args` (the command line without the program) and `stdin_text`, then closes its
        stdin; returns the process, now running that command, or None when it cannot take it
        (it has exited, or an argument is not UTF-8: the line is JSON), and then it is closed."""
        try:
            line = json.dumps(args) + "\n"
            "".join(args).encode("utf-8")  # a lone surrogate (a path that is not UTF-8) would be refused
        except UnicodeEncodeError:
            self.close()
            return None
        payload = line + (stdin_text or "")
        try:
            if len(payload) <= 16384:  # fits the empty pipe's buffer: written without blocking
                self.proc.stdin.write(payload)
                self.proc.stdin.close()
            else:
                threading.Thread(target=_write_and_close, args=(self.proc, payload), daemon=True).start()
        except (BrokenPipeError, OSError):
            self.close()
            return None
        return self.proc

    def close(self):
        try:
            self.proc.stdin.close()  # end of input before a command line: it exits 0 at once
        except OSError:
            pass
        threading.Thread(target=self._reap, daemon=True).start()

    def _reap(self):
        try:
            self.proc.wait(timeout=10)
        except subprocess.TimeoutExpired:
            self.proc.kill()
            self.proc.wait()
        self.proc.stdout.close()
        self.proc.stderr.close()


_standby = {}  # executable -> its Standby (one at a time; a new executable closes the old one's)


def standby_enabled():
    """VDBAKE_STANDBY=0 turns standbys off (every preview bake starts its own process), to
    measure the difference (scripts/bench_live --no-standby)."""
    return os.environ.get("VDBAKE_STANDBY", "1") != "0"


def prepare_standby(exe):
    """Starts a standby for `exe` unless one is already waiting; closes any other's."""
    if not standby_enabled():
        return
    current = _standby.get(exe)
    if current is not None and current.fits(exe):
        return
    close_standbys()
    try:
        _standby[exe] = Standby(exe)
    except OSError:
        pass  # the bake will start its own process, and say what is wrong with `exe`


def take_standby(exe):
    """The standby waiting for `exe`, now the caller's (hand it a command), or None."""
    standby = _standby.pop(exe, None)
    if standby is None:
        return None
    if not standby.fits(exe) or not standby_enabled():
        standby.close()
        return None
    return standby


def close_standbys():
    while _standby:
        _standby.popitem()[1].close()
