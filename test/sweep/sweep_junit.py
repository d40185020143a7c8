"""Run a unittest suite and write JUnit XML (one <testcase> per test method; a skip is a
<skipped message="reason"/>), for scripts/test_sweep. Also loads scripts/relay_sweep as a module."""

import importlib.machinery
import importlib.util
import os
import sys
import time
import traceback
import unittest
from xml.sax.saxutils import escape, quoteattr

HERE = os.path.dirname(os.path.abspath(__file__))
REPO = os.path.dirname(os.path.dirname(HERE))
RELAY_SWEEP = os.path.join(REPO, "scripts", "relay_sweep")


def load_relay_sweep():
    loader = importlib.machinery.SourceFileLoader("relay_sweep", RELAY_SWEEP)
    spec = importlib.util.spec_from_loader("relay_sweep", loader)
    mod = importlib.util.module_from_spec(spec)
    loader.exec_module(mod)
    return mod


class _Result(unittest.TextTestResult):
    def __init__(self, *a, **k):
        super().__init__(*a, **k)
        self.cases = []  # (test, outcome, text, seconds)
        self._t0 = {}

    def startTest(self, test):
        self._t0[test.id()] = time.monotonic()
        super().startTest(test)

    def _done(self, test, outcome, text=""):
        self.cases.append((test, outcome, text, time.monotonic() - self._t0.get(test.id(), time.monotonic())))

    def addSuccess(self, test):
        super().addSuccess(test)
        self._done(test, "pass")

    def addFailure(self, test, err):
        super().addFailure(test, err)
        self._done(test, "failure", "".join(traceback.format_exception(*err)))

    def addError(self, test, err):
        super().addError(test, err)
        self._done(test, "error", "".join(traceback.format_exception(*err)))

    def addSkip(self, test, reason):
        super().addSkip(test, reason)
        self._done(test, "skipped", reason)


def run(suite_name, tests, xml_path):
    runner = unittest.TextTestRunner(resultclass=_Result, verbosity=2, stream=sys.stdout)
    result = runner.run(tests)
    if xml_path:
        os.makedirs(os.path.dirname(os.path.abspath(xml_path)), exist_ok=True)
        fails = sum(1 for c in result.cases if c[1] == "failure")
        errs = sum(1 for c in result.cases if c[1] == "error")
        skips = sum(1 for c in result.cases if c[1] == "skipped")
        total = sum(c[3] for c in result.cases)
        lines = ['<?xml version="1.0" encoding="UTF-8"?>',
                 f'<testsuite name="{suite_name}" tests="{len(result.cases)}" failures="{fails}" '
                 f'errors="{errs}" skipped="{skips}" time="{total:.3f}">']
        for test, outcome, text, secs in result.cases:
            cls = f"{suite_name}.{type(test).__name__}"
            name = test.id().split(".")[-1]
            lines.append(f'  <testcase classname="{cls}" name="{name}" time="{secs:.3f}">')
            if outcome in ("failure", "error"):
                first = text.strip().splitlines()[-1] if text.strip() else outcome
                lines.append(f"    <{outcome} message={quoteattr(first[:500])}>{escape(text)}</{outcome}>")
            elif outcome == "skipped":
                lines.append(f"    <skipped message={quoteattr(text)}/>")
                lines.append(f"    <system-out>{escape('skipped: ' + text)}</system-out>")
            lines.append("  </testcase>")
        lines.append("</testsuite>")
        with open(xml_path, "w", encoding="utf-8") as fh:
            fh.write("\n".join(lines) + "\n")
    return 0 if result.wasSuccessful() and result.testsRun > 0 else 1


def main(suite_name, module):
    """python3 test_x.py [--junit FILE]"""
    xml = None
    if "--junit" in sys.argv:
        xml = sys.argv[sys.argv.index("--junit") + 1]
    tests = unittest.defaultTestLoader.loadTestsFromModule(module)
    return run(suite_name, tests, xml)
