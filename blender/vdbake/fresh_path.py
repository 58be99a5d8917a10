"""A path Blender has never read, for every import of a bake.

Blender 4.5 and later keep each volume file's grid list, metadata and transforms in a cache
shared by the whole process and keyed by the file's path, and never drop a file's entry
(source/blender/blenkernel/intern/volume_grid_file_cache.cc: `unload_unused` frees unused grid
trees, not the file's entry). A re-bake written to the same path would show the first bake's
voxels until Blender restarts, whatever the Volume does (a new datablock, unloading its grids,
clearing its path: all tried, none helps). So every import points the Volume at links to the
bake's files in a folder of its own, `BAKE_DIR/.vdbake-links/HOST-PID.N/`, with names and frame
numbers unchanged: a path string no Blender process has seen, in every version (one code path).

The links are symlinks (a later CLI re-bake is what they show), else hard links, else copies
(a file system without either). Saved .blend files never point at them: `on_save_pre` points
every Volume back at the bake's own files and `on_save_post` at the links again, so a saved
file opens anywhere the bake does. The folders are the session's: this process keeps its
newest `KEEP` unused ones (an undo step may point back at one), and removes those left by
processes of this host that have ended. A folder of another host (a bake folder on a shared
disk), or on Windows of any other process, goes only when `STALE_SECONDS` old: whether its
process lives cannot be asked from here. Copies are removed as soon as no Volume uses them (disk
space)."""

import itertools
import os
import re
import shutil
import socket
import sys
import time

import bpy

LINK_DIR = ".vdbake-links"
KEEP = 32  # Blender's default number of undo steps
STALE_SECONDS = 2 * 24 * 3600  # another host's folder, or another process's on Windows: stale when this old
# This machine's name as a folder name may hold it (no separators; '-' ends it before the pid).
HOST = re.sub(r"[^A-Za-z0-9_.]", "_", socket.gethostname()) or "host"
_counter = itertools.count(1)
# link folder -> "symlink" | "hardlink" | "copy", for this process's folders
_kinds = {}


def _folder_owner(name):
    """(host, pid, n) of a link folder's name HOST-PID.N, or None. Host None: a name PID.N, as
    folders were named before hosts were (taken as this host's)."""
    host, dash, rest = name.rpartition("-")
    pid, dot, n = rest.partition(".")
    if not (dot and pid.isdigit() and n.isdigit()):
        return None
    return (host if dash else None, int(pid), int(n))


def link_folder_of(path):
    """The link folder `path` lies in, or None when it is a bake's own file."""
    folder = os.path.dirname(os.path.abspath(path))
    if os.path.basename(os.path.dirname(folder)) == LINK_DIR and _folder_owner(os.path.basename(folder)):
        return folder
    return None


def original(path):
    """The bake's own file behind a link (or `path` itself)."""
    if link_folder_of(path) is None:
        return path
    return os.path.join(os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(path)))),
                        os.path.basename(path))


def _link(target, link):
    try:
        os.symlink(os.path.relpath(target, os.path.dirname(link)), link)
        return "symlink"
    except (OSError, NotImplementedError):  # Windows without the privilege, FAT
        pass
    try:
        os.link(target, link)
        return "hardlink"
    except OSError:
        shutil.copy2(target, link)
        return "copy"


def fresh_paths(paths):
    """{bake file: its link in a new folder} for the files of one import (one bake folder).
    Where no folder can be made there (a read-only farm share), the bake's own paths: Blender
    4.5+ then shows what it first read of them this session."""
    base = os.path.join(os.path.dirname(os.path.abspath(paths[0])), LINK_DIR)
    folder = None
    try:
        while folder is None:
            folder = os.path.join(base, "%s-%d.%d" % (HOST, os.getpid(), next(_counter)))
            try:
                os.makedirs(folder)
            except FileExistsError:  # an earlier process with this pid: take the next number
                folder = None
        out, kinds = {}, set()
        for p in paths:
            link = os.path.join(folder, os.path.basename(p))
            kinds.add(_link(os.path.abspath(p), link))
            out[p] = link
    except OSError:
        if folder is not None:
            shutil.rmtree(folder, ignore_errors=True)
        return {p: p for p in paths}
    _kinds[folder] = "copy" if "copy" in kinds else kinds.pop()
    return out


def _used_folders():
    return {f for f in (link_folder_of(bpy.path.abspath(v.filepath)) for v in bpy.data.volumes if v.filepath) if f}


def _process_alive(pid):
    if sys.platform == "win32":
        return None  # os.kill(pid, 0) would end the process there: judged by age instead
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    except PermissionError:
        return True
    return True


def remove_unused(bake_dir):
    """Removes the link folders of `bake_dir` that nothing needs any more (see the module)."""
    base = os.path.join(bake_dir, LINK_DIR)
    try:
        names = os.listdir(base)
    except OSError:
        return
    used = _used_folders()
    mine = []
    for name in names:
        folder = os.path.join(base, name)
        owner = _folder_owner(name)
        if folder in used or owner is None:
            continue
        host, pid, number = owner
        here = host is None or host == HOST
        if here and pid == os.getpid():
            mine.append((number, folder))
            continue
        alive = _process_alive(pid) if here else None
        if alive is None:
            try:
                alive = time.time() - os.path.getmtime(folder) <= STALE_SECONDS
            except OSError:  # removed meanwhile by its own session
                continue
        if not alive:
            shutil.rmtree(folder, ignore_errors=True)
    mine.sort()
    kept = 0
    for _, folder in reversed(mine):
        if _kinds.get(folder) != "copy" and kept < KEEP:
            kept += 1
            continue
        shutil.rmtree(folder, ignore_errors=True)
        _kinds.pop(folder, None)


_saved_paths = []  # (Volume, its link path), between save_pre and save_post


@bpy.app.handlers.persistent
def on_save_pre(*_args):
    _saved_paths.clear()
    for vol in bpy.data.volumes:
        if vol.library is not None:
            continue  # linked from another .blend: not ours to change (nor saved in this one)
        path = bpy.path.abspath(vol.filepath) if vol.filepath else ""
        if path and link_folder_of(path) and os.path.exists(original(path)):
            _saved_paths.append((vol, vol.filepath))
            vol.filepath = _relative_like(original(path), vol.filepath)


@bpy.app.handlers.persistent
def on_save_post(*_args):
    for vol, path in _saved_paths:
        try:
            vol.filepath = path
        except ReferenceError:  # removed by another save_pre handler
            pass
    _saved_paths.clear()


def _relative_like(path, like):
    """`path` written relative to the .blend (//) when `like` was."""
    if like.startswith("//") and bpy.data.filepath:
        try:
            return bpy.path.relpath(path)
        except ValueError:
            pass
    return path


HANDLERS = ((bpy.app.handlers.save_pre, on_save_pre), (bpy.app.handlers.save_post, on_save_post))


def register():
    for handlers, fn in HANDLERS:
        if fn not in handlers:
            handlers.append(fn)


def unregister():
    for handlers, fn in HANDLERS:
        if fn in handlers:
            handlers.remove(fn)
