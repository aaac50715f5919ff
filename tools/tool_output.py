"""The CLI's output and input rules for the Python tools (docs/cli.md, "Outputs and their safety").

The rules are the CLI's own (src/app/safe_output.h), asked of the binary (`wmr check-output`), so a
tool refuses exactly what `wmr ... --out` refuses: an existing output is kept unless --force, and then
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
import subprocess
import sys
import tempfile

EXIT_INPUT = 2  # the CLI's exit code for bad input and refused outputs
FIGURES = "figures"  # the marker kind of a folder of figures


def fail(prog, msg):
    """Ends the tool as the CLI ends on bad input: the message on stderr, exit 2."""
    print(f"{prog}: {msg}", file=sys.stderr)
    sys.exit(EXIT_INPUT)


# What a malformed input that passed the readers' checks raises in a tool's computation.
MALFORMED = (KeyError, TypeError, AttributeError, IndexError, ValueError)


def malformed(prog, e):
    """Ends the tool on an input that is not what wmr writes, without a traceback (WMR_DEBUG=1
    shows it: a tool's own bug is not an input's fault)."""
    if os.environ.get("WMR_DEBUG"):
        raise e
    fail(prog, f"an input is not what wmr writes ({type(e).__name__}: {e}); WMR_DEBUG=1 shows where")


def add_force(ap):
    ap.add_argument("--force", action="store_true",
                    help="replace existing outputs (only a regular file, or a folder of figures a tool wrote)")


def _check_output(prog, wmr_bin, args):
    """`wmr check-output ARGS`: the CLI's own rules (src/app/safe_output.h). The normalised path,
    or exit 2 with the CLI's refusal."""
    try:
        res = subprocess.run([wmr_bin, "check-output", *args], capture_output=True)
    except OSError as e:
        fail(prog, f"{wmr_bin}: cannot run it ({e.strerror}): build wmr (tools/setup.sh) or pass --wmr")
    if res.returncode == 0:
        return os.fsdecode(res.stdout.rstrip(b"\n"))
    fail(prog, os.fsdecode(res.stderr).strip() or f"`{wmr_bin} check-output` failed (exit {res.returncode})")


def output_file(prog, path, force, wmr_bin, what="--out"):
    """The normalised target for one output file; exit 2 if the CLI would refuse it."""
    return _check_output(prog, wmr_bin, ["--as", what] + (["--force"] if force else []) + ["--", os.fsencode(path)])


def output_folder(prog, path, force, wmr_bin, kind=FIGURES, what="--out", create=True):
    """The normalised folder, made with its marker when absent (create False: checked only); exit
    2 if the CLI would refuse it (an existing folder without --force, a folder not wmr's, another
    kind of wmr output)."""
    return _check_output(prog, wmr_bin, ["--kind", kind, "--as", what] + (["--force"] if force else [])
                         + (["--create"] if create else []) + ["--", os.fsencode(path)])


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


def open_regular(path, newline=None, binary=False):
    """A regular file opened for reading text (UTF-8; bytes with binary); OSError for a missing
    one, ValueError for anything else (a FIFO would block, a device never end: checked on the
    opened file)."""
    fd = os.open(path, os.O_RDONLY | os.O_NONBLOCK | os.O_NOCTTY)
    try:
        if not stat.S_ISREG(os.fstat(fd).st_mode):
            raise ValueError(f"{path} is not a regular file")
        f = os.fdopen(fd, "rb") if binary else os.fdopen(fd, "r", encoding="utf-8", newline=newline)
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
