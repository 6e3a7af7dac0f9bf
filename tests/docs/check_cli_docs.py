#!/usr/bin/env python3
"""docs/cli.md against `terrainfo --help` and `terrainfo <cmd> --help`.

    check_cli_docs.py TERRAINFO SRCROOT

For every subcommand that `terrainfo --help` lists, docs/cli.md must have a line `terrainfo CMD` in
its synopsis (the first code block) and a section `## `terrainfo CMD``; the option tables of that
section (every table whose first header cell is `option`, up to the next `## ` heading) must list
exactly the options of `terrainfo CMD --help`, with the same defaults and value shapes.

The option tables of docs/cli.md, one format for every subcommand:

    | option | default | meaning |                  (further columns, e.g. `values`, are ignored)
    |---|---|---|
    | `--alpha A` | 0.6 | ... |
    | `-q`, `--quiet` | off | ... |                 every name of an option (-q and --quiet)
    | `--dem PATH`, `--mesh PATH` | — | ... |        several options in one row share the default
    | `--compare DIR_A DIR_B` | — | ... |            two metavars: CLI11's `TEXT x 2`
    | `--view NAME ...` | — | ... |                  `...`: repeatable, CLI11's `TEXT ...`

The option cell is the backticked spans: a span is an option name (or several, `-q, --quiet`)
followed by its metavars. The default cell is one of

    required            --help says REQUIRED
    off                 a flag (--help shows no value type) that is off unless given
    — (or -, empty)     --help shows no default (and no REQUIRED)
    `VALUE` or a number --help shows =VALUE (numbers compared as numbers; − is read as -)
    as for `CMD`        the default the row of the same option in CMD's section gives
    anything else       a description (e.g. "640 (generated sets), 1024 (photo sets)"):
                        --help must show no default, so that a literal default is never hidden

A row whose last cell begins "MPI builds only" documents an option of the MPI build: checked
like any other when `terrainfo --version` says "MPI: yes", and it must then be absent from --help
otherwise. The number of metavars must match the option's value type: none for a flag, two for `x 2`,
`...` for a repeatable option, one otherwise. Every mismatch is reported with the command, the
option and both sides; the exit code is 1 when there is any.
"""

import os
import re
import subprocess
import sys

COLUMN = 30  # CLI11's default column width for option names
MPI_ONLY = "MPI builds only"  # a row whose meaning starts so is checked only in an MPI build


def fail_usage():
    print(__doc__.split("\n\n")[1], file=sys.stderr)
    sys.exit(2)


def run_help(binary, args):
    out = subprocess.run([binary] + args + ["--help"], stdout=subprocess.PIPE,
                         stderr=subprocess.PIPE, universal_newlines=True, timeout=60)
    if out.returncode != 0:
        raise SystemExit("%s %s --help exited with %d: %s" % (
            binary, " ".join(args), out.returncode, out.stderr.strip()))
    return out.stdout


def parse_subcommands(text):
    """Names listed under `Subcommands:` of the top-level --help."""
    subs = []
    in_subs = False
    for line in text.splitlines():
        if line.startswith("Subcommands:"):
            in_subs = True
            continue
        if in_subs:
            m = re.match(r"^  (\S+)", line)
            if m and not line.startswith(" " * COLUMN):
                subs.append(m.group(1))
    return subs


class HelpOption:
    def __init__(self, names, type_, default, required, raw):
        self.names = names          # e.g. ['-q', '--quiet']
        self.type = type_           # '' for a flag, else e.g. 'INT', 'TEXT x 2', 'TEXT ...'
        self.default = default      # None when --help shows none
        self.required = required
        self.raw = raw

    @property
    def key(self):
        return [n for n in self.names if n.startswith("--")][0] if any(
            n.startswith("--") for n in self.names) else self.names[0]

    def arity(self):
        if not self.type:
            return 0
        if self.type.endswith("..."):
            return "..."
        m = re.search(r"\bx (\d+)$", self.type)
        return int(m.group(1)) if m else 1


def parse_help_options(text):
    """Options of a CLI11 --help: `  --name TYPE=DEFAULT [REQUIRED] [Needs:/Excludes: ...]  text`.
    The name part is padded to column 30; a longer one has its description on the next line."""
    lines = text.splitlines()
    opts = []
    in_opts = False
    for i, line in enumerate(lines):
        if line.startswith("Options:"):
            in_opts = True
            continue
        if not in_opts:
            continue
        if re.match(r"^\S", line):  # another block (Subcommands:, ...)
            in_opts = False
            continue
        if not re.match(r"^  -", line):
            continue
        nxt = lines[i + 1] if i + 1 < len(lines) else ""
        if nxt.startswith(" " * COLUMN) or len(line) <= COLUMN:
            name_part = line.strip()
        else:
            name_part = line[:COLUMN].strip()
        raw = name_part
        # Decorations CLI11 appends: Needs:/Excludes: lists (to the end), REQUIRED.
        name_part = re.sub(r"\s+(Needs|Excludes):.*$", "", name_part)
        required = False
        if re.search(r"\sREQUIRED$", name_part):
            required = True
            name_part = re.sub(r"\s+REQUIRED$", "", name_part)
        first, _, rest = name_part.partition(" ")
        names = [n for n in first.split(",") if n]
        rest = rest.strip()
        default = None
        m = re.match(r"^(.*?)=(\S*)$", rest)
        if m:
            rest, default = m.group(1), m.group(2)
        if "--help" in names:
            continue
        opts.append(HelpOption(names, rest, default, required, raw))
    return opts


def md_sections(text):
    """{command: [lines]} for the `## `terrainfo CMD`` sections."""
    sections = {}
    current = None
    for line in text.splitlines():
        m = re.match(r"^## `terrainfo (\w+)`", line)
        if m:
            current = m.group(1)
            sections[current] = []
            continue
        if line.startswith("## "):
            current = None
            continue
        if current:
            sections[current].append(line)
    return sections


def split_row(line):
    cells = line.strip()
    if cells.startswith("|"):
        cells = cells[1:]
    if cells.endswith("|"):
        cells = cells[:-1]
    # A `\|` inside a cell is not a separator.
    parts = re.split(r"(?<!\\)\|", cells)
    return [p.strip() for p in parts]


class DocOption:
    def __init__(self, name, metavars, default_cell, line_no, row_names, mpi_only=False):
        self.name = name
        self.mpi_only = mpi_only
        self.metavars = metavars
        self.default_cell = default_cell
        self.line_no = line_no
        self.row_names = row_names


def parse_option_cell(cell):
    """[(name, [metavars])] from a cell of backticked spans."""
    result = []
    for span in re.findall(r"`([^`]*)`", cell):
        tokens = [t.rstrip(",") for t in span.split()]
        tokens = [t for t in tokens if t]
        names = []
        metavars = []
        for t in tokens:
            if t.startswith("-") and not metavars:
                names.append(t)
            else:
                metavars.append(t)
        for n in names:
            result.append((n, metavars))
    return result


def option_tables(section_lines, first_line_no):
    """DocOptions of every table of the section whose first header cell is `option`."""
    opts = []
    i = 0
    while i < len(section_lines):
        line = section_lines[i]
        if line.startswith("|"):
            header = [c.lower() for c in split_row(line)]
            j = i + 1
            rows = []
            while j < len(section_lines) and section_lines[j].startswith("|"):
                rows.append((j, section_lines[j]))
                j += 1
            if header and header[0] == "option" and "default" in header:
                d = header.index("default")
                for (k, row) in rows[1:]:  # rows[0] is |---|
                    cells = split_row(row)
                    parsed = parse_option_cell(cells[0])
                    names = [n for n, _ in parsed]
                    mpi_only = cells[-1].startswith(MPI_ONLY)
                    for name, metavars in parsed:
                        opts.append(DocOption(name, metavars,
                                              cells[d] if d < len(cells) else "",
                                              first_line_no + k, names, mpi_only))
            i = j
        else:
            i += 1
    return opts


def norm_number(s):
    s = s.replace("−", "-").replace(",", "") if re.fullmatch(r"[−\-+]?[\d,]*\.?\d+(e[−\-+]?\d+)?", s) else s
    try:
        return float(s)
    except ValueError:
        return None


def default_spec(cell, sections_opts, name, seen=()):
    """('required'|'flag'|'none'|'value'|'description', value) of a default cell."""
    c = cell.strip()
    low = c.lower()
    m = re.fullmatch(r"as for `?(\w+)`?", c)
    if m:
        cmd = m.group(1)
        if cmd in seen or cmd not in sections_opts:
            return ("error", "'%s' refers to no option table of `terrainfo %s`" % (c, cmd))
        for o in sections_opts[cmd]:
            if o.name == name:
                return default_spec(o.default_cell, sections_opts, name, seen + (cmd,))
        return ("error", "'%s', but the `%s` section has no %s" % (c, cmd, name))
    if low == "required":
        return ("required", None)
    if low == "off":
        return ("flag", None)
    if c in ("", "—", "-", "–"):
        return ("none", None)
    m = re.fullmatch(r"`([^`]*)`", c)
    if m:
        return ("value", m.group(1))
    if norm_number(c) is not None:
        return ("value", c.replace("−", "-"))
    return ("description", c)


def same_value(a, b):
    if a == b:
        return True
    na, nb = norm_number(a), norm_number(b)
    return na is not None and nb is not None and na == nb


def check_command(cmd, help_opts, doc_opts, sections_opts, errors, mpi_build):
    def err(msg):
        errors.append("terrainfo %s: %s" % (cmd, msg))

    help_names = {n for h in help_opts for n in h.names}
    for o in doc_opts:
        if o.mpi_only and not mpi_build and o.name in help_names:
            err("%s: docs/cli.md (line %d) says %s, but this build without MPI has it" % (
                o.name, o.line_no, MPI_ONLY))
    doc_opts = [o for o in doc_opts if mpi_build or not o.mpi_only]

    by_name = {}
    for o in doc_opts:
        if o.name in by_name:
            err("%s: listed twice in docs/cli.md (lines %d and %d)" % (
                o.name, by_name[o.name].line_no, o.line_no))
        by_name[o.name] = o
    help_names = {n for h in help_opts for n in h.names}
    for o in doc_opts:
        if o.name not in help_names:
            err("%s: in docs/cli.md (line %d) but not in `terrainfo %s --help`" % (
                o.name, o.line_no, cmd))
    for h in help_opts:
        documented = [by_name[n] for n in h.names if n in by_name]
        missing = [n for n in h.names if n not in by_name]
        if not documented:
            err("%s: in `terrainfo %s --help` (%s) but not in the option table of docs/cli.md "
                "## `terrainfo %s`" % ("/".join(h.names), cmd, h.raw, cmd))
            continue
        if missing:
            err("%s: docs/cli.md (line %d) lists %s but not %s" % (
                h.key, documented[0].line_no, ", ".join(o.name for o in documented),
                ", ".join(missing)))
        d = documented[0]
        where = "docs/cli.md line %d" % d.line_no
        # Value shape.
        arity = h.arity()
        doc_rep = "..." in d.metavars
        doc_n = len([m for m in d.metavars if m != "..."])
        if arity == 0 and doc_n:
            err("%s: --help shows a flag, %s gives it a value (%s)" % (
                h.key, where, " ".join(d.metavars)))
        elif arity == "..." and not doc_rep:
            err("%s: --help shows a repeatable option (%s), %s has no '...'" % (
                h.key, h.type, where))
        elif arity != 0 and arity != "..." and doc_rep:
            err("%s: %s shows '...', --help takes %s" % (h.key, where, h.type))
        elif arity not in (0, "...") and doc_n != arity:
            err("%s: --help takes %s value(s) (%s), %s shows %d metavar(s) (%s)" % (
                h.key, arity, h.type, where, doc_n, " ".join(d.metavars) or "none"))
        elif arity == "..." and doc_n != 1:
            err("%s: --help takes %s, %s shows %d metavar(s)" % (h.key, h.type, where, doc_n))
        # Default.
        kind, value = default_spec(d.default_cell, sections_opts, d.name)
        help_default = "required" if h.required else (
            "=" + h.default if h.default is not None else "no default")
        if kind == "error":
            err("%s: %s: %s" % (h.key, where, value))
        elif kind == "required":
            if not h.required:
                err("%s: %s says required, --help: %s" % (h.key, where, help_default))
        elif h.required:
            err("%s: --help says REQUIRED, %s says '%s'" % (h.key, where, d.default_cell))
        elif kind == "flag":
            if h.type:
                err("%s: %s says off (a flag), --help shows a value (%s)" % (h.key, where, h.type))
            elif h.default is not None:
                err("%s: %s says off, --help shows =%s" % (h.key, where, h.default))
        elif kind == "none" or kind == "description":
            if h.default is not None:
                err("%s: default differs: %s says '%s', --help says %s" % (
                    h.key, where, d.default_cell, h.default))
            if kind == "none" and not h.type:
                err("%s: a flag: %s should say 'off', not '%s'" % (h.key, where, d.default_cell))
        elif kind == "value":
            if h.default is None:
                err("%s: default differs: %s says %s, --help shows no default" % (
                    h.key, where, value))
            elif not same_value(value, h.default):
                err("%s: default differs: %s says %s, --help says %s" % (
                    h.key, where, value, h.default))


def main():
    if len(sys.argv) != 3:
        fail_usage()
    binary, root = sys.argv[1], sys.argv[2]
    path = os.path.join(root, "docs", "cli.md")
    text = open(path, encoding="utf-8").read()
    errors = []

    top = run_help(binary, [])
    version = subprocess.run([binary, "--version"], stdout=subprocess.PIPE,
                             universal_newlines=True, timeout=60).stdout
    mpi_build = re.search(r"^MPI: yes", version, re.M) is not None
    subs = parse_subcommands(top)
    if not subs:
        raise SystemExit("no subcommands found in `%s --help`" % binary)
    top_opts = parse_help_options(top)

    # The synopsis: the first code block.
    m = re.search(r"```\n(.*?)```", text, re.S)
    synopsis = m.group(1) if m else ""
    for o in top_opts:
        for n in o.names:
            if n.startswith("--") and n not in synopsis:
                errors.append("terrainfo: %s: in `terrainfo --help` but not in the synopsis of "
                              "docs/cli.md" % n)
    for s in subs:
        if not re.search(r"^terrainfo %s\b" % re.escape(s), synopsis, re.M):
            errors.append("terrainfo %s: not in the synopsis (first code block) of docs/cli.md" % s)
    listed = set(re.findall(r"^terrainfo (\w+)", synopsis, re.M))
    for s in sorted(listed - set(subs)):
        errors.append("terrainfo %s: in the synopsis of docs/cli.md but not a subcommand of "
                      "`terrainfo --help`" % s)

    sections = md_sections(text)
    # Line numbers: where each section starts.
    starts = {}
    for no, line in enumerate(text.splitlines(), 1):
        mm = re.match(r"^## `terrainfo (\w+)`", line)
        if mm:
            starts[mm.group(1)] = no + 1
    sections_opts = {cmd: option_tables(lines, starts[cmd]) for cmd, lines in sections.items()}

    checked = 0
    for s in subs:
        if s not in sections:
            errors.append("terrainfo %s: docs/cli.md has no section ## `terrainfo %s`" % (s, s))
            continue
        help_opts = parse_help_options(run_help(binary, [s]))
        if not help_opts:
            errors.append("terrainfo %s: no options parsed from --help" % s)
        if not sections_opts[s]:
            errors.append("terrainfo %s: the section ## `terrainfo %s` of docs/cli.md has no "
                          "option table (| option | default | meaning |)" % (s, s))
            continue
        check_command(s, help_opts, sections_opts[s], sections_opts, errors, mpi_build)
        checked += 1
        print("terrainfo %-9s %2d options in --help, %2d in docs/cli.md" % (
            s, len(help_opts), len({o.name for o in sections_opts[s]})))

    if errors:
        print("\ndocs/cli.md and --help disagree (%d):" % len(errors))
        for e in errors:
            print("  " + e)
        return 1
    print("docs/cli.md agrees with --help for %d subcommands" % checked)
    return 0


if __name__ == "__main__":
    sys.exit(main())
