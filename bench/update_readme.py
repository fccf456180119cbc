"""Inline the tables that bench/ wrote (bench/results/*.md) into README.md.

Between `<!-- bench:NAME -->` and `<!-- /bench:NAME -->` the README holds exactly the
content of bench/results/NAME, so every number there comes from a run of a bench script.

    python bench/update_readme.py
"""
import re
from pathlib import Path

HERE = Path(__file__).resolve().parent
README = HERE.parent / "README.md"


def main():
    text = README.read_text()

    def fill(m):
        name = m.group(1)
        body = (HERE / "results" / name).read_text().strip()
        return f"<!-- bench:{name} -->\n{body}\n<!-- /bench:{name} -->"

    new = re.sub(r"<!-- bench:(\S+) -->.*?<!-- /bench:\1 -->", fill, text, flags=re.S)
    README.write_text(new)
    print("README.md:", len(re.findall(r"<!-- bench:", new)), "tables inlined")


if __name__ == "__main__":
    main()
