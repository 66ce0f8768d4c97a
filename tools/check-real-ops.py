#!/usr/bin/python3
"""check-real-ops.py - reject engine arithmetic that would be garbage in the Q16.16 build.

Usage: check-real-ops.py [--clang CLANG] [-I DIR]... FILE.c...

Each file is parsed by clang (-fsyntax-only, JSON AST) with -DBK_REAL_CHECK, where bk_real.h
makes bk_real a `long double` that no other engine expression has. Every expression of that
type is then engine arithmetic on bk_real, and the rules of bk_real.h are checked on it:

  bare * or / (or *=, /=) on bk_real      -> use bk_mul(a, b) / bk_div(a, b)
  ++ or -- on bk_real                     -> x += BK_R(1.0)
  an int, float or double converted to bk_real, implicitly or by a cast
                                          -> BK_R(literal) or bk_from_int(i)
  bk_real converted to anything but a truth value
                                          -> keep it bk_real (compare, bk_floor, ...)
  any float or double expression          -> the engine has no floating type but bk_real
and notes (not failing) a BK_R(literal) that is 0 in Q16.16 (|x| < 2^-17)
(only in firmware/engine/; system headers are not checked). Every violation is printed as
file:line:col: message, and the exit status is 1 if there was one, 2 on a usage error.
"""
import argparse
import json
import os
import subprocess
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import bk_version  # noqa: E402

BK = "long double"           # bk_real in the check build
FLOATS = ("float", "double")  # nothing else may be floating point in the engine
LITERALS = ("IntegerLiteral", "FloatingLiteral")


def canon(node):
    t = node.get("type") or {}
    return t.get("desugaredQualType", t.get("qualType", ""))


def is_bk(node):
    return canon(node) == BK


def is_float(node):
    return canon(node) in FLOATS


def is_constant_literal(node):
    """A literal, or literals combined by unary/binary operators and parentheses (BK_R(-0.5))."""
    k = node.get("kind")
    if k in LITERALS:
        return True
    if k in ("ParenExpr", "UnaryOperator", "BinaryOperator", "ImplicitCastExpr"):
        return all(is_constant_literal(c) for c in node.get("inner", []))
    return False


def literal_value(node):
    """The value of a literal, possibly negated or parenthesised; None for anything else."""
    k = node.get("kind")
    inner = node.get("inner", [])
    try:
        if k == "FloatingLiteral":
            return float(node["value"])
        if k == "IntegerLiteral":
            return float(int(node["value"]))
    except (KeyError, ValueError):
        return None
    if k in ("ParenExpr", "ImplicitCastExpr") and len(inner) == 1:
        return literal_value(inner[0])
    if k == "UnaryOperator" and node.get("opcode") == "-" and len(inner) == 1:
        v = literal_value(inner[0])
        return None if v is None else -v
    return None


class Checker:
    def __init__(self, root):
        self.root = root
        self.file = None
        self.line = None
        self.pos = (None, 0, 0)
        self.found = set()
        self.notes = set()

    def track(self, loc):
        """clang's JSON omits file and line when they repeat: replay them in print order."""
        if not isinstance(loc, dict):
            return
        if "spellingLoc" in loc or "expansionLoc" in loc:
            self.track(loc.get("spellingLoc"))
            self.track(loc.get("expansionLoc"))
            return
        if "file" in loc:
            self.file = loc["file"]
        if "line" in loc:
            self.line = loc["line"]

    @staticmethod
    def col_of(loc):
        if not isinstance(loc, dict):
            return 0
        loc = loc.get("expansionLoc", loc)
        return loc.get("col", 0)

    def where(self, node):
        return self.pos

    def ours(self, path):
        return path is not None and os.path.realpath(path).startswith(self.root + os.sep)

    def note(self, node, msg):
        f, line, col = self.where(node)
        if self.ours(f) and os.path.basename(f) != "bk_real.h":
            self.notes.add((os.path.relpath(os.path.realpath(f)), line or 0, col, msg))

    def report(self, node, msg):
        f, line, col = self.where(node)
        if self.ours(f) and os.path.basename(f) != "bk_real.h":  # the layer itself
            self.found.add((os.path.relpath(os.path.realpath(f)), line or 0, col, msg))

    def walk(self, node):
        if isinstance(node, list):
            for n in node:
                self.walk(n)
            return
        if not isinstance(node, dict):
            return
        # Update the location state exactly as the printer wrote it: loc, then range.
        loc = node.get("loc")
        rng = node.get("range") if isinstance(node.get("range"), dict) else {}
        self.track(loc)
        if loc:  # declarations: their own location
            self.pos = (self.file, self.line, self.col_of(loc))
        self.track(rng.get("begin"))
        if not loc:  # expressions and statements: where they begin
            self.pos = (self.file, self.line, self.col_of(rng.get("begin")))
        self.track(rng.get("end"))
        skip = self.check(node)
        for key, val in node.items():
            if key in ("loc", "range", "type"):
                continue
            if isinstance(val, (dict, list)):
                if skip and key == "inner":
                    self.skip_tree(val)
                else:
                    self.walk(val)

    def skip_tree(self, node):
        """Walk without checking (a BK_R literal), only to keep the location state right."""
        if isinstance(node, list):
            for n in node:
                self.skip_tree(n)
        elif isinstance(node, dict):
            self.track(node.get("loc"))
            rng = node.get("range")
            if isinstance(rng, dict):
                self.track(rng.get("begin"))
                self.track(rng.get("end"))
            for key, val in node.items():
                if key not in ("loc", "range", "type") and isinstance(val, (dict, list)):
                    self.skip_tree(val)

    def check(self, n):
        """Report what is wrong with this node; True to skip its children."""
        k = n.get("kind", "")
        inner = n.get("inner", [])
        if k in ("BinaryOperator", "CompoundAssignOperator"):
            op = n.get("opcode", "")
            if op in ("*", "/", "*=", "/=") and (is_bk(n) or any(is_bk(c) for c in inner)):
                fn = "bk_mul" if op.startswith("*") else "bk_div"
                self.report(n, "bare '%s' on bk_real: use %s(a, b)" % (op, fn))
        elif k == "UnaryOperator" and n.get("opcode") in ("++", "--") and is_bk(n):
            self.report(n, "'%s' on bk_real: use += BK_R(1.0)" % n["opcode"])
        elif k in ("ImplicitCastExpr", "CStyleCastExpr"):
            ck = n.get("castKind", "")
            src = inner[0] if inner else {}
            if is_bk(n) and not is_bk(src) and ck not in ("LValueToRValue", "NoOp"):
                if k == "CStyleCastExpr" and is_constant_literal(src):
                    v = literal_value(src)
                    if v is not None and 0.0 < abs(v) < 2.0 ** -17:
                        self.note(n, "BK_R(%g) is 0 in Q16.16 (resolution 1.5e-5): a tolerance "
                                     "of exactly 0 in the fixed build" % v)
                    return True  # BK_R(literal): folded at compile time in every build
                self.report(n, "%s converted to bk_real: use BK_R(literal) or bk_from_int(i)"
                            % (canon(src) or "?"))
            elif is_bk(src) and not is_bk(n) and ck not in ("LValueToRValue", "NoOp",
                                                           "FloatingToBoolean", "ToVoid"):
                self.report(n, "bk_real converted to %s: keep it bk_real" % (canon(n) or "?"))
        elif k == "FloatingLiteral":
            self.report(n, "%s literal in the engine: use BK_R(%s)" % (canon(n), n.get("value", "x")))
        elif is_float(n) and k in ("DeclRefExpr", "MemberExpr", "CallExpr", "ArraySubscriptExpr",
                                   "VarDecl", "ParmVarDecl", "FieldDecl", "FunctionDecl"):
            self.report(n, "%s in the engine: use bk_real" % canon(n))
        return False


def main():
    ap = bk_version.parser(description=__doc__.split("\n")[0],
                           exit_codes='0 clean, 1 a finding (file:line:col: message), 2 usage')
    ap.add_argument("--clang", default="clang")
    ap.add_argument("--root", default="firmware/engine", help="only report in this directory")
    ap.add_argument("-I", dest="inc", action="append", default=[])
    ap.add_argument("files", nargs="+")
    a = ap.parse_args()
    root = os.path.realpath(a.root)
    found, notes = set(), set()
    for f in a.files:
        cmd = [a.clang, "-std=c99", "-fsyntax-only", "-DBK_REAL_CHECK", "-Xclang", "-ast-dump=json"]
        cmd += ["-I" + i for i in a.inc] + [f]
        r = subprocess.run(cmd, capture_output=True, text=True)
        if r.returncode != 0:
            sys.stderr.write(r.stderr)
            print("check-real-ops: clang could not parse %s" % f, file=sys.stderr)
            return 2
        c = Checker(root)
        c.walk(json.loads(r.stdout))
        found |= c.found
        notes |= c.notes
    for f, line, col, msg in sorted(notes):  # informational: they do not fail the check
        print("%s:%d:%d: note: %s" % (f, line, col, msg))
    for f, line, col, msg in sorted(found):
        print("%s:%d:%d: %s" % (f, line, col, msg))
    if found:
        print("check-real-ops: %d violation(s) of the bk_real rules (firmware/engine/bk_real.h)"
              % len(found), file=sys.stderr)
        return 1
    print("check-real-ops: %d files ok (no bare * or /, no mixed types, no float on bk_real)"
          % len(a.files))
    return 0


if __name__ == "__main__":
    sys.exit(main())
