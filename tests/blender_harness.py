"""What every add-on test does first, in any Blender it runs in (Debian's 3.4 as `blender -b -P`,
4.2+ as the `bpy` module from scripts/blender-env): validate the zip's manifest with that
Blender's own extension code, install the zip the way a user of that version would, and give
back the add-on's module name. Also the checks of "the add-on never writes into its own folder".

- 3.4-4.1: legacy add-on, bpy.ops.preferences.addon_install + addon_enable("vdbake").
- 4.2+: extension, bpy.ops.extensions.package_install_files(repo="user_default",
  enable_on_install=True); the module is bl_ext.user_default.vdbake.
User folders are the test's own (BLENDER_USER_* set by the shell script before Blender starts)."""

import hashlib
import importlib
import os
import sys

import bpy

EXTENSIONS = bpy.app.version >= (4, 2, 0)


def script_args():
    """The arguments after `--` (blender -P script -- ARGS, or python script -- ARGS)."""
    return sys.argv[sys.argv.index("--") + 1:] if "--" in sys.argv else sys.argv[1:]


def reset_to_factory():
    """The module starts with the user's startup file; `blender --factory-startup` does not."""
    bpy.ops.wm.read_factory_settings(use_empty=False)


def validate_manifest(zip_path):
    """Runs Blender's `extension validate` (bl_pkg's blender_ext.py, the code behind
    `blender --command extension validate`) on the zip in this process. Returns its exit code
    and output. 4.2+ only (3.4 has no extension code)."""
    import addon_utils
    import contextlib
    import io
    bl_pkg = next(os.path.join(p, "bl_pkg") for p in addon_utils.paths() if os.path.isdir(os.path.join(p, "bl_pkg")))
    sys.path.insert(0, os.path.join(bl_pkg, "cli"))
    try:
        import blender_ext
    finally:
        sys.path.pop(0)
    # The tags file Blender itself passes (bl_pkg/bl_extension_cli.py, cli_extension_handler).
    blender_ext.ARG_DEFAULTS_OVERRIDE.build_valid_tags = os.path.join(
        bl_pkg, "..", "..", "modules", "_bpy_internal", "extensions", "tags.py")
    out = io.StringIO()
    with contextlib.redirect_stdout(out), contextlib.redirect_stderr(out):
        try:
            rc = blender_ext.main(["validate", zip_path], args_internal=False, prog="blender --command extension")
        except SystemExit as e:
            rc = e.code
    return rc or 0, out.getvalue()


def install(zip_path):
    """Installs and enables the zip; returns the add-on's module name."""
    zip_path = os.path.abspath(zip_path)
    if EXTENSIONS:
        r = bpy.ops.extensions.package_install_files(filepath=zip_path, repo="user_default", enable_on_install=True)
        if r != {"FINISHED"}:
            raise RuntimeError("extensions.package_install_files returned %s" % r)
        name = "bl_ext.user_default.vdbake"
    else:
        bpy.ops.preferences.addon_install(filepath=zip_path, overwrite=True)
        bpy.ops.preferences.addon_enable(module="vdbake")
        name = "vdbake"
    if name not in bpy.context.preferences.addons:
        raise RuntimeError("%s is not enabled after the install" % name)
    return name


def finish(code):
    """Ends the process with `code`. The bpy module (4.2) can crash in Python's shutdown after
    a render (exit 139 for a passing test): flush and leave without it."""
    sys.stdout.flush()
    sys.stderr.flush()
    os._exit(code)


def run(main):
    """Runs a test script's main() and ends the process with its exit code (a traceback is
    exit 1), through finish()."""
    import traceback
    try:
        main()
        finish(0)
    except SystemExit as e:
        finish(e.code or 0)
    except BaseException:
        traceback.print_exc()
        finish(1)


def module(name, sub=None):
    return importlib.import_module(name + ("." + sub if sub else ""))


def folder_digest(folder):
    """{relative path: sha256} of the add-on's installed files, byte code excluded (Python
    writes __pycache__ there itself)."""
    out = {}
    for d, dirs, files in os.walk(folder):
        dirs[:] = [x for x in dirs if x != "__pycache__"]
        for f in files:
            p = os.path.join(d, f)
            with open(p, "rb") as fh:
                out[os.path.relpath(p, folder)] = hashlib.sha256(fh.read()).hexdigest()
    return out
