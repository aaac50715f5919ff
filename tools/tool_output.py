"""The CLI's output and input rules for the Python tools (docs/cli.md, "Outputs and their safety").

The rules are the CLI's own (src/app/safe_output.h), reached through the Python module, so a tool
refuses exactly what `wmr ... --out` refuses: an existing output is kept unless --force, and then
only a regular file (one output file) or a folder wmr marked as this kind (a folder of figures)
is written into, replacing only the files the tool writes. Every file is written beside its
target and renamed into place, so a reader never sees half a file. A malformed or unreadable
input is a message naming its file, exit 2, never a traceback.

    import tool_output as O
    out = O.output_file("report", a.out, a.force, a.wmr)        # before the work; exit 2 if refused
    O.write_text(out, text)                                      # atomic
    figures = O.output_folder("plots", a.out, a.force, a.wmr)  # made (marked) or checked
    text = O.read_input("report", path)                          # regular files only, never blocking
"""
import os
import stat
import sys
import tempfile

EXIT_INPUT = 2  # the CLI's exit code for bad input and refused outputs
FIGURES = "figures"  # the marker kind of a folder of figures


def fail(prog, msg):
    """Ends the tool as the CLI ends on bad input: the message on stderr, exit 2."""
    print(f"{prog}: {msg}", file=sys.stderr)
    sys.exit(EXIT_INPUT)


def add_force(ap):
    ap.add_argument("--force", action="store_true",
                    help="replace existing outputs (only a regular file, or a folder of figures a tool wrote)")


def module(prog, wmr_bin):
    """The Python module of the build `wmr_bin` belongs to (its python/ folder), or the one
    WMR_PYTHON names: never a module of another build beside a new binary."""
    where = os.environ.get("WMR_PYTHON") or os.path.join(os.path.dirname(os.path.abspath(wmr_bin)), "python")
    if where not in sys.path:
        sys.path.insert(0, where)
    try:
        import wmr
    except ImportError as e:
        fail(prog, f"the wmr Python module (for the output rules) is not importable from {where}: {e} "
                   "(build it with tools/setup.sh, or set WMR_PYTHON)")
    return wmr


def output_file(prog, path, force, wmr_bin, what="--out"):
    """The normalised target for one output file; exit 2 if the CLI would refuse it."""
    target, refusal = module(prog, wmr_bin)._output_file(path, force, what)
    if refusal:
        fail(prog, refusal)
    return target


def output_folder(prog, path, force, wmr_bin, kind=FIGURES, what="--out", create=True):
    """The normalised folder, made with its marker when absent (create False: checked only); exit
    2 if the CLI would refuse it (an existing folder without --force, a folder not wmr's, another
    kind of wmr output)."""
    target, refusal = module(prog, wmr_bin)._output_folder(path, force, kind, what, create)
    if refusal:
        fail(prog, refusal)
    return target


def _umask():
    m = os.umask(0)
    os.umask(m)
    return m


def replace_with(path, write, suffix=".tmp"):
    """Calls write(tmp) on a new file beside `path`, then renames it into place (the file's mode
    as a new file's under the umask)."""
    d = os.path.dirname(os.path.abspath(path))
    os.makedirs(d, exist_ok=True)
    fd, tmp = tempfile.mkstemp(prefix="." + os.path.basename(path) + ".", suffix=suffix, dir=d)
    os.close(fd)
    try:
        write(tmp)
        os.chmod(tmp, 0o666 & ~_umask())
        os.replace(tmp, path)
    except BaseException:
        if os.path.lexists(tmp):
            os.unlink(tmp)
        raise


def write_text(path, text):
    def write(tmp):
        with open(tmp, "w") as f:
            f.write(text)
    replace_with(path, write)


def open_regular(path, newline=None):
    """A regular file opened for reading text (UTF-8); OSError for a missing one, ValueError for
    anything else (a FIFO would block, a device never end: checked on the opened file)."""
    fd = os.open(path, os.O_RDONLY | os.O_NONBLOCK | os.O_NOCTTY)
    try:
        if not stat.S_ISREG(os.fstat(fd).st_mode):
            raise ValueError(f"{path} is not a regular file")
        f = os.fdopen(fd, "r", encoding="utf-8", newline=newline)
    except BaseException:
        os.close(fd)
        raise
    return f


def read_input(prog, path, what="input"):
    """The text of a regular file, read once; exit 2 naming the file otherwise."""
    try:
        with open_regular(path) as f:
            return f.read()
    except OSError as e:
        fail(prog, f"{path}: cannot read the {what}: {e.strerror or e}")
    except ValueError as e:  # not a regular file, or not UTF-8
        fail(prog, f"{path}: cannot read the {what}: {e}")
