"""Prints the closing line of a test run from meson's testlog.json: meson
tests, and inside them the CMocka cases and the CLI checks they ran.

usage: summary.py build/meson-logs/testlog.json [more testlog.json ...]
"""
import json
import re
import sys

tests = {"passed": 0, "failed": 0, "skipped": 0}
cases = {"passed": 0, "failed": 0}
for path in sys.argv[1:]:
    with open(path) as f:
        for line in f:
            t = json.loads(line)
            r = t["result"]
            key = "passed" if r == "OK" else "skipped" if r == "SKIP" else "failed"
            tests[key] += 1
            out = t.get("stdout", "") + t.get("stderr", "")
            cases["passed"] += sum(int(n) for n in re.findall(r"\[  PASSED  \] (\d+) test", out))
            cases["failed"] += sum(int(n) for n in re.findall(r"\[  FAILED  \] (\d+) test", out))
            m = re.search(r"(\d+) passed, (\d+) failed", out)
            if m and "[  PASSED  ]" not in out:
                cases["passed"] += int(m.group(1))
                cases["failed"] += int(m.group(2))
print(f"cases: {cases['passed']} passed, {cases['failed']} failed")
print(f"tests: {tests['passed']} passed, {tests['failed']} failed, {tests['skipped']} skipped")
sys.exit(1 if tests["failed"] or cases["failed"] or not tests["passed"] else 0)
