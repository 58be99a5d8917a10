"""The Quality menu, from what the command line declares: `vdbake list --json` prints the bake
request's options (`bake_options`: name, flag, type, default, choices, help), so a preset added
to vdbake appears here without an add-on release. Entries: "Recipe" (the recipe's own
[quality], no flag passed), one per --quality choice, and "Target error" (--target-error with
the value beside the menu). No bpy here: ui.py turns these into the EnumProperty's items."""

from . import runner

RECIPE = "RECIPE"
TARGET_ERROR = "TARGET_ERROR"
# Stable enum numbers: a .blend stores the number, so a preset added to vdbake later must not
# shift the meaning of a saved choice. Choices take 1.. in vdbake's order.
_NUMBER = {RECIPE: 0, TARGET_ERROR: 100}

_cache = {}  # (exe, mtime) -> {flag: option}


def options(exe):
    """{flag: option} of `vdbake list --json`'s bake_options; raises VdbakeError."""
    key = runner.executable_key(exe)
    if key not in _cache:
        listing = runner.run_json(exe, ["list", "--json"])
        if "bake_options" not in listing:
            raise runner.VdbakeError("%s declares no bake_options (vdbake list --json): update vdbake" % exe)
        _cache.clear()
        _cache[key] = {o["flag"]: o for o in listing["bake_options"]}
    return _cache[key]


def quality_entries(exe):
    """[(identifier, label, description, number)] for the Quality menu, and the default's id."""
    opts = options(exe)
    quality = opts["--quality"]
    entries = [(RECIPE, "Recipe", "The recipe's own [quality] table (no --quality passed)", _NUMBER[RECIPE])]
    for i, choice in enumerate(quality["choices"]):
        entries.append((choice, choice.capitalize(), "--quality %s: %s" % (choice, quality.get("help", "")), i + 1))
    if "--target-error" in opts:
        entries.append((TARGET_ERROR, "Target Error", "--target-error: " + opts["--target-error"].get("help", ""),
                        _NUMBER[TARGET_ERROR]))
    return entries, quality.get("default", RECIPE)


def bake_flags(choice, target_error):
    """The command-line flags for a Quality choice: none for Recipe, --target-error VALUE for
    Target Error (the value is required), --quality CHOICE otherwise."""
    if choice in ("", RECIPE):
        return []
    if choice == TARGET_ERROR:
        if not target_error.strip():
            raise runner.VdbakeError("Quality is Target Error: give the error (e.g. 0.01, or density=0.01)")
        return ["--target-error", target_error.strip()]
    return ["--quality", choice]


def live_flags(choice, target_error, recipe_target_error):
    """The flags of a live preview bake: a draft, quick to see, where a draft keeps the user's
    choice; the choice itself where a draft would override it. Target Error passes its value
    (--target-error, as the final bake); Recipe with a recipe whose [quality] holds target_error
    passes nothing (--quality would conflict with it: exit 2); Recipe otherwise, and every
    preset, bakes --quality draft (a preset against a recipe's target_error fails as the final
    bake does, so the preview shows the error the Bake button would)."""
    if choice == TARGET_ERROR:
        return bake_flags(choice, target_error)
    if choice in ("", RECIPE) and recipe_target_error:
        return []
    return ["--quality", "draft"]
