"""The settings' documentation, generated from the library's table
(src/api/settings.c, through rtl_setting_*): the list in include/rtlab.h.

    python3 -m rtlab.settings_doc                        # print the list
    python3 -m rtlab.settings_doc --write include/rtlab.h   # rewrite it there
"""
import argparse
import sys
import textwrap
from pathlib import Path

from .scene import settings

BEGIN, END = " * (settings)\n", " * (end of settings)\n"


def header_block():
    """The comment lines between BEGIN and END: each key with its default,
    then its description wrapped under it."""
    lines = []
    for key, default, doc in settings():
        lines.append(f' *   {key} = "{default}"')
        lines += [" *       " + part for part in textwrap.wrap(doc, 66, break_on_hyphens=False)]
    return "".join(line + "\n" for line in lines)


def rewritten(header):
    """header's text with the generated list in place of the one there."""
    a, b = header.index(BEGIN) + len(BEGIN), header.index(END)
    return header[:a] + header_block() + header[b:]


def main(argv=None):
    ap = argparse.ArgumentParser(prog="python3 -m rtlab.settings_doc", description=__doc__.split("\n")[0])
    ap.add_argument("--write", metavar="RTLAB_H", help="rewrite the list in this header")
    args = ap.parse_args(argv)
    if not args.write:
        sys.stdout.write(header_block())
        return 0
    path = Path(args.write)
    path.write_text(rewritten(path.read_text()))
    return 0


if __name__ == "__main__":
    sys.exit(main())
