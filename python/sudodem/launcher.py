"""The ``sudodem`` launcher: ``sudodem [-jN] [-x] [-n] script.py args...``.

Runs the script with everything of the namespace already imported (``O``, every class,
``utils`` and its functions, ``math``), as SudoDEM's launcher does. Without ``-x`` it drops into
an interactive prompt afterwards when the terminal is interactive.
"""
import argparse
import builtins
import code
import os
import sys


def _parser(prog):
    p = argparse.ArgumentParser(prog=prog, description="Run a sudodem (SudoDEM-style) simulation script.")
    p.add_argument("-j", "--threads", type=int, default=None, help="number of worker threads (default: all cores)")
    p.add_argument("-x", "--exit", action="store_true", help="exit when the script ends")
    p.add_argument("-n", "--nogui", action="store_true", help="accepted for SudoDEM compatibility (there is no GUI)")
    p.add_argument("script", nargs="?", help="the script to run")
    p.add_argument("args", nargs=argparse.REMAINDER, help="arguments passed to the script in sys.argv")
    return p


def run(argv=None, dim=3):
    prog = "sudodem2d" if dim == 2 else "sudodem"
    a = _parser(prog).parse_args(argv)
    from . import _core
    if a.threads is not None:
        if a.threads < 1:
            print(f"{prog}: -j must be >= 1", file=sys.stderr)
            return 2
        _core.setNumThreads(a.threads)
    ns = {"__name__": "__main__", "__builtins__": builtins}
    pkg = "sudodem.dim2" if dim == 2 else "sudodem"
    exec(f"from {pkg} import *\nfrom {pkg} import utils\nfrom {pkg}.utils import *\nfrom math import *\n", ns)
    status = 0
    if a.script:
        path = a.script
        ns["__file__"] = path
        sys.argv = [path] + list(a.args)
        sys.path.insert(0, os.path.dirname(os.path.abspath(path)))
        with open(path) as f:
            src = f.read()
        try:
            exec(compile(src, path, "exec"), ns)
        except SystemExit as e:
            status = e.code if isinstance(e.code, int) else (0 if e.code is None else 1)
            a.exit = True
    if not a.exit and sys.stdin is not None and sys.stdin.isatty():
        code.interact(banner=f"{prog} {_core.__version__}: O, utils and all classes are loaded", local=ns)
    O = ns.get("O")
    if O is not None:
        try:
            O.pause()
        except Exception:
            pass
    return status


def main():
    sys.exit(run(sys.argv[1:], 3))


def main2d():
    sys.exit(run(sys.argv[1:], 2))
