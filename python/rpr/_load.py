"""Which copy of the compiled module this process runs: the one built for the highest x86-64 level the processor
supports (python/CMakeLists.txt builds _rpr for any x86-64 and, by default, _rpr_x86_64_v3 for AVX2 and FMA and
_rpr_x86_64_v4 for AVX-512), or the one the environment variable RPR_CPU_LEVEL names ("baseline" for _rpr, or a
level such as "x86-64-v3")."""

import importlib
import importlib.util
import os

LEVELS = ("x86-64-v2", "x86-64-v3", "x86-64-v4")


def module_name(level):
    """The module built for ``level``: "_rpr" for "baseline", else "_rpr_" and the level with underscores."""
    return "_rpr" if level == "baseline" else "_rpr_" + level.replace("-", "_")


def _importable(package, level):
    return importlib.util.find_spec("%s.%s" % (package, module_name(level))) is not None


def load(package):
    """The compiled module and its level: RPR_CPU_LEVEL's if set, else the highest level the processor supports of
    those the package was built with, else the baseline."""
    from . import _cpu

    supported = list(_cpu.supported_levels())
    wanted = os.environ.get("RPR_CPU_LEVEL", "").strip()
    if wanted:
        if wanted != "baseline" and wanted not in LEVELS:
            raise ImportError("RPR_CPU_LEVEL=%r: expected 'baseline' or one of %s" % (wanted, ", ".join(LEVELS)))
        if wanted != "baseline" and wanted not in supported:
            raise ImportError("RPR_CPU_LEVEL=%r: this processor does not support it (it supports: %s)"
                              % (wanted, ", ".join(supported) or "none of the x86-64 levels"))
        if not _importable(package, wanted):
            raise ImportError("RPR_CPU_LEVEL=%r: the package was not built for it (python/CMakeLists.txt, "
                              "RPR_PYTHON_CPU_LEVELS)" % wanted)
        level = wanted
    else:
        level = next((lv for lv in reversed(supported) if _importable(package, lv)), "baseline")
    return importlib.import_module("%s.%s" % (package, module_name(level))), level
