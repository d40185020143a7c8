#!/usr/bin/python3
"""Abbreviate a `rosservice call` answer of ~plan_relay and put it into README.md between the
readme_example markers (scripts/readme_example). Keeps the rosservice text of every scalar line,
shows the first position, the first 3 values of each per-slot array, and the first and last
history rows."""
import re
import sys

BEGIN, END = "<!-- readme_example:begin -->", "<!-- readme_example:end -->"


def abbreviate(text):
    out, lines, i = [], text.splitlines(), 0
    while i < len(lines):
        line = lines[i]
        m = re.match(r"^(\s*)(\w+): \[(.*)\]$", line)
        if m and m.group(3).strip():  # a per-slot array: the first 3 values
            values = [v.strip() for v in m.group(3).split(",")]
            shown = ", ".join(values[:3]) + (", ..." if len(values) > 3 else "")
            out.append(f"{m.group(1)}{m.group(2)}: [{shown}]  # {len(values)} values")
        elif re.match(r"^\s*positions: $", line) or line.startswith("history: "):
            indent = len(line) - len(line.lstrip())
            block = []
            i += 1
            while i < len(lines) and (len(lines[i]) - len(lines[i].lstrip()) > indent):
                block.append(lines[i])
                i += 1
            items, cur = [], []
            for b in block:
                if b.strip() == "-":
                    if cur:
                        items.append(cur)
                    cur = [b]
                else:
                    cur.append(b)
            if cur:
                items.append(cur)
            out.append(line)
            out.extend(items[0])
            if line.startswith("history: ") and len(items) > 1:
                if len(items) > 2:
                    out.append(f"  # ... {len(items) - 2} more iterates, the last one:")
                out.extend(items[-1])
            elif len(items) > 1:
                out.append(" " * (indent + 2) + f"# ... {len(items) - 1} more positions")
            continue
        else:
            out.append(line)
        i += 1
    return "\n".join(out)


def main():
    answer = open(sys.argv[1]).read()
    readme_path = sys.argv[2]
    readme = open(readme_path).read()
    a, b = readme.index(BEGIN), readme.index(END)
    block = BEGIN + "\n```yaml\n" + abbreviate(answer) + "\n```\n" + END
    open(readme_path, "w").write(readme[:a] + block + readme[b + len(END):])


if __name__ == "__main__":
    main()
