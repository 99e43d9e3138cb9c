#!/usr/bin/env python3
"""The layering rules of ARCHITECTURE.md, checked on the sources' includes and code.

  check_layering.py [ROOT] [--app-sql]

ROOT is the repository root (default: two folders above this script), so the script can be run on
a scratch copy. Each rule is an independent check; any finding prints `path:line: rule: text` and
ends with exit code 1, none with 0.

  engine     a file under engine/ includes nothing from sweep/, fit/, app/ or calib/
  fit        a file under fit/ includes nothing from engine/, sweep/, app/ or calib/
  laws       a law header (engine/laws/*.hpp, laws-common/**) includes no engine/material.hpp and
             names no `Material` in its code (a law takes plain numbers)
  app-sql    a file under app/ holds no raw SQL: no string literal with a SELECT, INSERT, UPDATE,
             DELETE, CREATE or ATTACH statement, no sweep::Stmt, no sqlite3 (the store's queries
             belong to sweep/)
  kinds      a scene kind owns its vocabulary: no string literal in engine/, sweep/ or calib/,
             outside engine/protocols/ and engine/protocol.cpp (the table), is a kind's name
             ("shear", or 'shear' inside SQL) or names a kind's own status ("stage1_failure").
             The kinds and their statuses are read from engine/protocols/*.cpp (its `kKind`, and
             each `{NAME, StatusClass::...}` of its spec).

An include counts by where it points: "fit/x.hpp" from the root, and "../fit/x.hpp" from the
including file's folder. Comments do not count; for `Material`, `Stmt` and `sqlite3` string
literals do not either.
"""
import os
import re
import sys

# The app-sql check: on since the report query API (sweep/query.hpp) landed. `--app-sql` is kept
# for the bites test's cases.
CHECK_APP_SQL = True

SOURCE_EXT = (".hpp", ".cpp", ".h", ".hh", ".cc", ".ipp", ".inl")
ENGINE_MAY_NOT = ("sweep", "fit", "app", "calib")
FIT_MAY_NOT = ("engine", "sweep", "app", "calib")
MATERIAL_HEADER = "engine/material.hpp"
SQL_STATEMENT = re.compile(r"\b(SELECT|INSERT|UPDATE|DELETE|CREATE|ATTACH)\b")
SQL_API = re.compile(r"\b(Stmt|sqlite3\w*)\b")
INCLUDE = re.compile(r'[ \t]*#[ \t]*include[ \t]*([<"])([^>"]+)[>"]')


def lex(text):
    """(code, literals): the text with comments blanked and string literals emptied (newlines
    kept, so line numbers hold), and the string literals as (line, contents)."""
    out, lits = [], []
    i, n, line = 0, len(text), 1
    while i < n:
        c = text[i]
        if text.startswith("//", i):
            j = text.find("\n", i)
            j = n if j < 0 else j
            out.append(" " * (j - i))
            i = j
        elif text.startswith("/*", i):
            j = text.find("*/", i + 2)
            j = n if j < 0 else j + 2
            body = text[i:j]
            out.append(re.sub(r"[^\n]", " ", body))
            line += body.count("\n")
            i = j
        elif c == "R" and text.startswith('R"', i) and not (i and (text[i - 1].isalnum() or text[i - 1] == "_")):
            k = text.find("(", i + 2)
            delim = text[i + 2:k]
            end = text.find(")" + delim + '"', k)
            end = n if end < 0 else end
            body = text[k + 1:end]
            lits.append((line, body))
            out.append('R""')
            out.append("\n" * body.count("\n"))
            line += body.count("\n")
            i = min(n, end + len(delim) + 2)
        elif c == '"' or (c == "'" and not (i and text[i - 1].isalnum())):  # not a digit separator
            j = i + 1
            while j < n and text[j] != c and text[j] != "\n":
                j += 2 if text[j] == "\\" else 1
            if c == '"':
                lits.append((line, text[i + 1:j]))
            out.append(c + c)
            i = j + 1
        else:
            if c == "\n":
                line += 1
            out.append(c)
            i += 1
    return "".join(out), lits


def sources(root, folder):
    base = os.path.join(root, folder)
    for d, dirs, files in os.walk(base):
        dirs.sort()
        for f in sorted(files):
            if f.endswith(SOURCE_EXT):
                yield os.path.relpath(os.path.join(d, f), root).replace(os.sep, "/")


def includes(root, rel, text):
    """(line, include as written, where it points relative to the root) of each #include."""
    code, _ = lex(text)  # an #include inside a comment does not count; lex keeps the lines
    rows = text.split("\n")
    for k, row in enumerate(code.split("\n")):
        if not re.match(r"[ \t]*#[ \t]*include\b", row):
            continue
        m = INCLUDE.match(rows[k])  # the literal was emptied in `code`: read it from the text
        if not m:
            continue
        inc = m.group(2)
        targets = {os.path.normpath(inc)}
        if m.group(1) == '"':
            targets.add(os.path.normpath(os.path.join(os.path.dirname(rel), inc)))
        yield k + 1, inc, {t.replace(os.sep, "/") for t in targets}


def top(path):
    return path.split("/", 1)[0]


def check_includes(root, folder, forbidden, rule, findings):
    for rel in sources(root, folder):
        text = open(os.path.join(root, rel), encoding="utf-8", errors="replace").read()
        for lineno, inc, targets in includes(root, rel, text):
            bad = sorted(top(t) for t in targets if top(t) in forbidden)
            if bad:
                findings.append(f"{rel}:{lineno}: {rule}: includes \"{inc}\" ({bad[0]}/)")


def law_headers(root):
    laws = [r for r in sources(root, "engine/laws") if r.endswith((".hpp", ".h"))]
    return laws + list(sources(root, "laws-common"))


def check_laws(root, findings):
    for rel in law_headers(root):
        text = open(os.path.join(root, rel), encoding="utf-8", errors="replace").read()
        for lineno, inc, targets in includes(root, rel, text):
            if MATERIAL_HEADER in targets:
                findings.append(f"{rel}:{lineno}: laws: includes \"{inc}\" (a law takes plain numbers)")
        code, _ = lex(text)
        for k, row in enumerate(code.split("\n"), 1):
            if re.search(r"\bMaterial\b", row):
                findings.append(f"{rel}:{k}: laws: names Material (a law takes plain numbers): {row.strip()}")


def check_app_sql(root, findings):
    for rel in sources(root, "app"):
        text = open(os.path.join(root, rel), encoding="utf-8", errors="replace").read()
        code, lits = lex(text)
        for lineno, s in lits:  # lineno: where the literal starts
            if m := SQL_STATEMENT.search(s):
                shown = " ".join(s.split())[:60]
                findings.append(f"{rel}:{lineno}: app-sql: SQL {m.group(1)} in a string literal: \"{shown}\"")
        for k, row in enumerate(code.split("\n"), 1):
            if re.match(r"[ \t]*#[ \t]*include\b", row):
                continue  # includes: below
            for name in dict.fromkeys(SQL_API.findall(row)):
                findings.append(f"{rel}:{k}: app-sql: uses {name}: {row.strip()}")
        for lineno, inc, _ in includes(root, rel, text):
            if re.search(r"\bsqlite3", inc):
                findings.append(f"{rel}:{lineno}: app-sql: includes \"{inc}\"")


KIND_DECL = re.compile(r'constexpr\s+const\s+char\s*\*\s*(k\w+)\s*=\s*"(\w+)"')
STATUS_ENTRY = re.compile(r'\{\s*(k\w+|"\w+")\s*,\s*StatusClass::')
KIND_FOLDERS = ("engine", "sweep", "calib")
KIND_ALLOWED = ("engine/protocols/", "engine/protocol.cpp")


def kind_vocabulary(root):
    """(kinds, statuses): every protocol's kind name and its own statuses, from its sources."""
    kinds, statuses = set(), set()
    for rel in sources(root, "engine/protocols"):
        text = open(os.path.join(root, rel), encoding="utf-8", errors="replace").read()
        consts = dict(KIND_DECL.findall(text))
        if "kKind" in consts:
            kinds.add(consts["kKind"])
        for name in STATUS_ENTRY.findall(text):
            statuses.add(name.strip('"') if name.startswith('"') else consts.get(name, name))
    return kinds, statuses


def check_kinds(root, findings):
    kinds, statuses = kind_vocabulary(root)
    if not kinds:
        findings.append("engine/protocols: kinds: no kKind found (the vocabulary cannot be checked)")
        return kinds, statuses
    status_word = re.compile(r"\b(" + "|".join(map(re.escape, sorted(statuses))) + r")\b") if statuses else None
    for folder in KIND_FOLDERS:
        for rel in sources(root, folder):
            if rel.startswith(KIND_ALLOWED):
                continue
            text = open(os.path.join(root, rel), encoding="utf-8", errors="replace").read()
            _, lits = lex(text)
            for lineno, lit in lits:
                named = [k for k in kinds if lit == k or f"'{k}'" in lit or f'\\"{k}\\"' in lit]
                if named:
                    findings.append(f"{rel}:{lineno}: kinds: a string literal names the scene kind \"{named[0]}\"")
                if status_word and (m := status_word.search(lit)):
                    findings.append(f"{rel}:{lineno}: kinds: a string literal names the kind status \"{m.group(1)}\"")
    return kinds, statuses


def main(argv):
    args = [a for a in argv if not a.startswith("--")]
    app_sql = CHECK_APP_SQL or "--app-sql" in argv
    root = os.path.abspath(args[0] if args else os.path.join(os.path.dirname(__file__), "..", ".."))
    # an honest run: every folder checked holds sources (a wrong root finds nothing and fails)
    for folder in ("engine", "engine/laws", "engine/protocols", "fit", "app", "laws-common"):
        if not any(True for _ in sources(root, folder)):
            print(f"check_layering: no sources under {root}/{folder}: wrong root?")
            return 2
    findings = []
    check_includes(root, "engine", ENGINE_MAY_NOT, "engine", findings)
    check_includes(root, "fit", FIT_MAY_NOT, "fit", findings)
    check_laws(root, findings)
    kinds, statuses = check_kinds(root, findings)
    sql = []
    check_app_sql(root, sql)
    if app_sql:
        findings += sql
    else:
        print(f"app-sql: off (switched on when the report query API lands); it would report {len(sql)} findings")
    for f in findings:
        print(f)
    checked = "engine, fit, laws" + (", app-sql" if app_sql else "") + ", kinds"
    print(f"check_layering: {len(findings)} findings ({checked}; {len(law_headers(root))} law headers; "
          f"kinds {sorted(kinds)}, their statuses {sorted(statuses)})")
    return 1 if findings else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
