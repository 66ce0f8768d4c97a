#!/usr/bin/python3
"""bezkick's version and the command-line conventions the Python tools share.

The version is read from firmware/engine/bk_version.h, the one place it is written; one-line
usage errors, `--version`, exit codes in the help, old flag spellings refused with a pointer to
the new one (docs/cli.md)."""
import argparse
import os
import re
import sys

_H = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "firmware", "engine", "bk_version.h")


def version():
    with open(_H, encoding="utf-8") as f:
        m = re.search(r'#define BEZKICK_VERSION "([^"]+)"', f.read())
    return m.group(1) if m else "unknown"


def add_version_argument(ap):
    """--version on an argparse parser."""
    ap.add_argument("--version", action="version", version="%(prog)s (bezkick) " + version())


class Parser(argparse.ArgumentParser):
    """argparse with bezkick's conventions: a usage error is one line on stderr and exit 2
    (argparse's default prints the whole usage block first)."""

    def error(self, message):
        sys.stderr.write("%s: %s (see --help)\n" % (self.prog, message))
        sys.exit(2)


class _Renamed(argparse.Action):
    def __call__(self, parser, namespace, values, option_string=None):
        parser.error("%s is now %s" % (option_string, self.help_new))


def parser(prog=None, description=None, exit_codes=None, **kw):
    """A Parser with --version and, when given, the exit codes at the end of --help."""
    kw.setdefault("formatter_class", argparse.RawDescriptionHelpFormatter)
    epilog = "\n\n".join(e for e in (kw.pop("epilog", None),
                                       ("exit codes: " + exit_codes) if exit_codes else None) if e)
    ap = Parser(prog=prog, description=description, epilog=epilog or None, **kw)
    add_version_argument(ap)
    return ap


def renamed(ap, old, new):
    """Refuse the old spelling `old` of a flag with a one-line pointer to `new` (hidden from
    --help)."""
    act = ap.add_argument(old, nargs="?", action=_Renamed, help=argparse.SUPPRESS)
    act.help_new = new


def library_main(doc, prog):
    """The command line of a module that is a library of other tools: --help and --version
    work, anything else (or nothing) is refused with exit 2."""
    ap = parser(prog=prog, description=doc.split("\n")[0] +
                " This module is used by the other tools and has no command of its own.",
                exit_codes="0 --help/--version, 2 anything else")
    ap.parse_args()
    ap.error("nothing to run: this is a library module (see --help)")


if __name__ == "__main__":
    library_main(__doc__, "bk_version.py")
