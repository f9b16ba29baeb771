"""Verdicts changed since the previous report, and why (issue 32).

The previous verdicts are kept in the store (STORE/previous_verdicts.json); where that file is
missing they are read from the verdict table of the report about to be overwritten and kept
there, so that regenerating the report compares with the same previous one. Delete the file
to compare with the current report instead. A verdict is named by its behaviour, experiment
and its place among that pair's rows.
"""
import json
import os
import re

from .core import NC, word
from .rules import REMOVED, RULES, WINDOWS

FILE = "previous_verdicts.json"
WORDS = {"**holds**": "holds", "**does not hold**": "does not hold", "**not comparable**": "not comparable",
         "**undecided** (numbers missing)": "undecided", "not run yet": "not run yet",
         "stale (scene changed)": "stale"}
UNRAN_WORD = {"stale (scene changed)": "stale", "not run yet": "not run yet"}
STALE_WHY = "its members are stale: their scene (or specimen scene) changed since they were stored; not run again yet"


def parse(md):
    """[{key, exp, word, text}] of the SPEC 10 table of a report."""
    out, inside = [], False
    for line in md.splitlines():
        if line.startswith("| behaviour | experiment |"):
            inside = True
            continue
        if inside and not line.startswith("|"):
            if out:
                break
            continue
        if not inside or line.startswith("|---"):
            continue
        cells = [c.strip() for c in re.split(r"(?<!\\)\|", line)[1:-1]]
        exp = re.match(r"\[([A-Z0-9]+)\]", cells[1])
        w = next((v for k, v in WORDS.items() if k in cells[-2]), cells[-2])
        out.append(dict(key=cells[0].split()[0], exp=exp.group(1) if exp else cells[1], word=w,
                        text=cells[-1].replace("\\|", "|")))
    return out


def previous(store_dir, md_path):
    """(verdicts, where from) of the previous report; ([], why) where there is none."""
    path = os.path.join(store_dir, FILE)
    if os.path.isfile(path):
        with open(path) as f:
            d = json.load(f)
        return d["verdicts"], d["source"]
    if not os.path.isfile(md_path):
        return [], "no previous report"
    with open(md_path) as f:
        md = f.read()
    when = re.search(r"report written ([0-9-]+ [0-9:]+ UTC)", md)
    source = f"`{os.path.basename(md_path)}` as written {when.group(1) if when else '(date unknown)'}"
    got = parse(md)
    if got:
        with open(path, "w") as f:
            json.dump({"source": source, "verdicts": got}, f, indent=1)
            f.write("\n")
    return got, source


def numbered(rows):
    """{(key, exp, n): row}: n counts the rows of one behaviour and experiment."""
    seen, out = {}, {}
    for r in rows:
        k = (r["key"], r["exp"])
        seen[k] = seen.get(k, 0) + 1
        out[k + (seen[k],)] = r
    return out


def cause(rule_id, holds, text):
    rule = RULES[rule_id]
    if holds == NC:
        return "not comparable: " + text.split("; not comparable: ", 1)[1].rsplit(f" (rule {rule_id}", 1)[0]
    if holds is None and "; waiting for " in text:   # core.Section.verdict: judged members to run
        return "waiting for " + text.split("; waiting for ", 1)[1].rsplit(f" (rule {rule_id}", 1)[0]
    if rule.change and rule.change.startswith("tightened"):
        return "tightened rule: " + rule.change[len("tightened: "):]
    if rule.change == "new window":
        return "new window: s is now read as the " + WINDOWS[rule.window]["text"]
    return "the numbers changed (rule unchanged)"


def lines(sections, store_dir, md_path, unran=lambda sec: None):
    """unran(sec): the verdict word of a section with no current job ("stale (scene changed)",
    "not run yet"), None where it has one."""
    prev, source = previous(store_dir, md_path)
    out = ["## Verdicts changed since the previous report and why", ""]
    if not prev:
        return out + [f"No previous verdicts to compare with ({source}).", ""]
    new_rows = [dict(key=k, exp=sec.id, word=word(h).strip("*").split("**")[0], rule=rid, holds=h, text=t)
                for sec in sections for k, h, t, rid in sec.verdicts]
    new_rows = [dict(r, word=r["word"].replace(" (numbers missing)", "")) for r in new_rows]
    for r, sec in zip(new_rows, [sec for sec in sections for _ in sec.verdicts]):
        if unran(sec):
            r["word"], r["unran"] = UNRAN_WORD.get(unran(sec), unran(sec)), unran(sec)
    old, new = numbered(prev), numbered(new_rows)
    table = []
    for k, r in new.items():
        o = old.get(k)
        if o is None:
            table.append([f"{k[0]} / {k[1]}", r["rule"], "-", r["word"],
                          "new rule" + ("; " + cause(r["rule"], r["holds"], r["text"]) if r["holds"] == NC else "")])
        elif o["word"] != r["word"]:
            why = (STALE_WHY if r["unran"].startswith("stale") else "not run yet") if r.get("unran") \
                else cause(r["rule"], r["holds"], r["text"])
            table.append([f"{k[0]} / {k[1]}", r["rule"], o["word"], r["word"], why])
    for k, o in old.items():
        if k not in new:
            why = REMOVED.get(f"{k[0]}-{k[1]}", "no rule of rules.py gives it")
            table.append([f"{k[0]} / {k[1]}", "-", o["word"], "removed", why])
    removed = sum(1 for row in table if row[3] == "removed")
    out += [f"Compared with the verdicts of {source} (kept in `{os.path.join(store_dir, FILE)}`): "
            f"{len(table) - removed} of {len(new)} verdicts changed or were added, {removed} removed; "
            f"the others read as before.", ""]
    if table:
        out += ["| behaviour / experiment | rule | before | now | why |", "|---|---|---|---|---|"]
        out += ["| " + " | ".join(c.replace("|", "\\|").rstrip("; ") for c in row) + " |" for row in table]
        out.append("")
    return out
