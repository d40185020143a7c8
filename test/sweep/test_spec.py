"""Unit tests of relay_sweep's spec: expansion, stable job ids, and validation errors (the field
and the rule, exit 2, no traceback). Needs no relay_plan: run by scripts/test_sweep.

    /usr/bin/python3 test/sweep/test_spec.py [--junit FILE]
"""

import copy
import json
import os
import shlex
import shutil
import subprocess
import sys
import tempfile
import unittest

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import sweep_junit  # noqa: E402

rs = sweep_junit.load_relay_sweep()
REPO = sweep_junit.REPO
EXAMPLE = os.path.join(REPO, "config", "sweeps", "example.yaml")


class SpecBase(unittest.TestCase):
    def setUp(self):
        self.tmp = tempfile.mkdtemp(prefix="sweep_spec_")
        self.base = os.path.join(self.tmp, "scene.yaml")
        shutil.copy(os.path.join(REPO, "config", "paper_free.yaml"), self.base)

    def tearDown(self):
        shutil.rmtree(self.tmp, ignore_errors=True)

    def spec(self, **kw):
        s = {"base": "scene.yaml", "modes": ["ao"]}
        s.update(kw)
        return s

    def jobs(self, spec, base_sha="b" * 64):
        return rs.expand(rs.parse_spec(spec, self.tmp), base_sha)

    def error(self, spec):
        with self.assertRaises(rs.SpecError) as cm:
            self.jobs(spec)
        return str(cm.exception)


class Expansion(SpecBase):
    def test_example_spec_is_twelve_jobs(self):
        raw = rs.load_yaml(EXAMPLE)
        norm = rs.parse_spec(raw, os.path.dirname(EXAMPLE))
        jobs = rs.expand(norm, "0" * 64)
        self.assertEqual(len(jobs), 12)
        self.assertEqual([j["mode"] for j in jobs[:3]], ["ao", "static", "ferry"])
        self.assertEqual([j["inputs"]["horizon_s"] for j in jobs[::3]], [40, 60, 80, 100])
        self.assertEqual(len({j["id"] for j in jobs}), 12)
        self.assertEqual(jobs[0]["set"], [["slot_s", 1], ["horizon_s", 40]])

    def test_grid_is_crossed_zip_is_paired(self):
        jobs = self.jobs(self.spec(grid={"horizon_s": [40, 60], "max_speed_mps": [30, 50]},
                                   zip={"source_power_dbm": [0, 10, 20], "relay_power_dbm": [5, 15, 25]},
                                   modes=["ao", "static"]))
        self.assertEqual(len(jobs), 2 * 2 * 3 * 2)
        for j in jobs:
            self.assertEqual(j["inputs"]["relay_power_dbm"], j["inputs"]["source_power_dbm"] + 5)
        # order: first grid key slowest, modes fastest
        self.assertEqual([j["inputs"]["horizon_s"] for j in jobs[:12]], [40] * 12)
        self.assertEqual([j["mode"] for j in jobs[:2]], ["ao", "static"])

    def test_two_zip_groups_are_crossed(self):
        jobs = self.jobs(self.spec(zip=[{"horizon_s": [40, 60]}, {"slot_s": [1, 2, 4]}]))
        self.assertEqual(len(jobs), 6)

    def test_ranges(self):
        self.assertEqual(rs.expand_values("r", {"from": 0, "to": 300, "step": 50}),
                         [0, 50, 100, 150, 200, 250, 300])
        self.assertEqual(rs.expand_values("r", {"from": 0.1, "to": 0.5, "step": 0.1}),
                         [0.1, 0.2, 0.3, 0.4, 0.5])
        self.assertEqual(rs.expand_values("r", {"from": 10, "to": 0, "step": -5}), [10, 5, 0])
        self.assertEqual(rs.expand_values("r", {"from": 0, "to": 7, "step": 3}), [0, 3, 6])

    def test_ids_are_stable_and_depend_on_the_inputs_only(self):
        spec = self.spec(grid={"horizon_s": [40, 60]}, modes=["ao", "ferry"])
        a = [j["id"] for j in self.jobs(spec)]
        # the same spec from another directory (another base path, the same content): same ids
        other = tempfile.mkdtemp(prefix="sweep_spec_other_")
        try:
            shutil.copy(self.base, os.path.join(other, "elsewhere.yaml"))
            spec2 = dict(spec, base="elsewhere.yaml")
            b = [j["id"] for j in rs.expand(rs.parse_spec(spec2, other), "b" * 64)]
        finally:
            shutil.rmtree(other)
        self.assertEqual(a, b)
        # known value: the canonical JSON of the inputs, SHA-256, first 16 hex digits
        inputs = {"base_sha256": "b" * 64, "set": [["horizon_s", 40]], "mode": "ao", "seed": None,
                  "starts": None}
        import hashlib
        self.assertEqual(a[0], hashlib.sha256(rs.canonical(inputs).encode()).hexdigest()[:16])
        # another base content, value, mode or seed: another id
        self.assertNotEqual(a, [j["id"] for j in self.jobs(spec, base_sha="c" * 64)])
        self.assertNotEqual(a[0], self.jobs(self.spec(grid={"horizon_s": [41]}))[0]["id"])
        self.assertNotEqual(self.jobs(self.spec(seeds=[1]))[0]["id"],
                            self.jobs(self.spec(seeds=[2]))[0]["id"])
        # an added value keeps the ids of the others (a grown sweep reuses its finished jobs)
        grown = [j["id"] for j in self.jobs(dict(spec, grid={"horizon_s": [40, 60, 80]}))]
        self.assertEqual(grown[:4], a)

    def test_variables_and_random_draws(self):
        spec = self.spec(seeds={"from": 1, "to": 5, "step": 1},
                         random={"ex": {"uniform": [900, 1700], "decimals": 1},
                                 "ey": {"choice": [-100, -200]}},
                         grid={"radius_m": [0, 100]},
                         set={"eves": [{"position": ["$ex", "$ey", 0], "uncertainty_radius_m": "$radius_m"}],
                              "initial_path.seed": "$seed"})
        jobs = self.jobs(spec)
        self.assertEqual(len(jobs), 10)
        keys = [[k for k, _ in j["set"]] for j in jobs]
        self.assertTrue(all(k == ["eves", "initial_path.seed"] for k in keys),
                        "radius_m is a variable (used as $radius_m), not passed as --set radius_m")
        by_seed = {}
        for j in jobs:
            eve = j["set"][0][1][0]
            self.assertTrue(900 <= eve["position"][0] <= 1700)
            self.assertIn(eve["position"][1], (-100, -200))
            self.assertEqual(eve["uncertainty_radius_m"], j["inputs"]["radius_m"])
            self.assertEqual(j["set"][1][1], j["seed"])
            by_seed.setdefault(j["seed"], set()).add(tuple(eve["position"]))
        # one seed, one scene, at every radius
        self.assertTrue(all(len(v) == 1 for v in by_seed.values()))
        self.assertGreater(len({next(iter(v)) for v in by_seed.values()}), 1)
        # repeatable, and a documented stream: Random("relay_sweep/<seed>/<name>")
        import random
        want = round(random.Random("relay_sweep/3/ex").uniform(900, 1700), 1)
        self.assertEqual(rs.draw(3, "ex", {"uniform": [900, 1700], "decimals": 1}), want)

    def test_seed_key(self):
        jobs = self.jobs(self.spec(seeds=[4, 7], seed_key="initial_path.seed"))
        self.assertEqual([j["set"] for j in jobs], [[["initial_path.seed", 4]], [["initial_path.seed", 7]]])

    def test_command_line_is_plain_and_quoted(self):
        job = self.jobs(self.spec(set={"eves": [[1, 2, 0]], "initial_path.planner": "prmstar"}))[0]
        line = rs.command_line(job, "/opt/my bin/relay_plan", "/d/base/x.yaml", "/d/jobs/ID/out", 3)
        argv = shlex.split(line)
        self.assertEqual(argv[:5], ["/opt/my bin/relay_plan", "--config", "/d/base/x.yaml", "--mode", "ao"])
        self.assertEqual(argv[5:7], ["--starts", "3"])
        self.assertIn("eves=[[1, 2, 0]]", argv)
        self.assertIn('initial_path.planner="prmstar"', argv)
        self.assertEqual(argv[-3:], ["--quiet", "--out", "/d/jobs/ID/out"])
        # every value is JSON, which relay_plan's YAML reader reads as flow YAML
        for a in argv:
            if "=" in a and not a.startswith("/"):
                json.loads(a.split("=", 1)[1])


class Validation(SpecBase):
    def check(self, spec, *fragments):
        msg = self.error(spec)
        for f in fragments:
            self.assertIn(f, msg)
        return msg

    def test_unknown_key(self):
        self.check(self.spec(grids={"horizon_s": [1]}), "grids: unknown key")

    def test_missing_base(self):
        s = self.spec()
        del s["base"]
        self.check(s, "base: required key missing")
        self.check(self.spec(base="nope.yaml"), "base: no such file")

    def test_empty_list(self):
        self.check(self.spec(grid={"horizon_s": []}), "grid.horizon_s: empty list")
        self.check(self.spec(modes=[]), "modes: must be a non-empty list")

    def test_zip_of_unequal_length(self):
        self.check(self.spec(zip={"source_power_dbm": [0, 10], "relay_power_dbm": [0, 10, 20]}),
                   "zip: lists of unequal length", "source_power_dbm has 2", "relay_power_dbm has 3")

    def test_range_rules(self):
        self.check(self.spec(grid={"horizon_s": {"from": 10, "to": 50, "step": 0}}),
                   "grid.horizon_s.step: must not be 0")
        self.check(self.spec(grid={"horizon_s": {"from": 10, "to": 50, "step": -1}}),
                   "grid.horizon_s.step: goes away from 'to'")
        self.check(self.spec(grid={"horizon_s": {"from": 10, "to": 50}}),
                   "grid.horizon_s.step: required key missing")
        self.check(self.spec(grid={"horizon_s": {"from": 10, "to": 50, "by": 1, "step": 1}}),
                   "grid.horizon_s: unknown key 'by'")
        self.check(self.spec(grid={"horizon_s": {"from": 0, "to": 1e9, "step": 1}}), "too long")
        self.check(self.spec(grid={"horizon_s": 40}), "grid.horizon_s: must be a list")

    def test_modes(self):
        self.check(self.spec(modes=["ao", "fast"]), "modes[1]: unknown mode 'fast'")
        self.check(self.spec(modes=["ao", "ao"]), "modes: a mode is listed twice")

    def test_parameters(self):
        self.check(self.spec(grid={"horizon_s": [1]}, zip={"horizon_s": [2]}),
                   "zip.horizon_s: defined twice (also in grid.horizon_s)")
        self.check(self.spec(grid={"bad key": [1]}), "not a valid parameter name")
        self.check(self.spec(set={"eves": [["$ex", 0, 0]]}), "set.eves: $ex is not a parameter")
        self.check(self.spec(set={"x": "$seed"}), "$seed needs seeds")
        self.check(self.spec(grid={"horizon_s": [1]}, set={"horizon_s": 5}),
                   "set.horizon_s: also swept in grid.horizon_s")
        self.check(self.spec(grid={"horizon_s": [float("nan")]}), "grid.horizon_s[0]: must be finite")

    def test_random_and_seeds(self):
        self.check(self.spec(random={"ex": {"uniform": [0, 1]}}, set={"a": "$ex"}), "random: needs seeds")
        self.check(self.spec(seeds=[1], random={"ex": {"uniform": [1, 0]}}, set={"a": "$ex"}),
                   "random.ex.uniform: lo must be <= hi")
        self.check(self.spec(seeds=[1], random={"ex": {"gauss": [0, 1]}}, set={"a": "$ex"}),
                   "random.ex: unknown key 'gauss'")
        self.check(self.spec(seeds=[1], random={"ex": {"uniform": [0, 1]}}),
                   "random.ex: not used")
        self.check(self.spec(seeds=[1, 1]), "seeds: a seed is listed twice")
        self.check(self.spec(seeds=[1.5]), "seeds[0]: must be an integer")
        self.check(self.spec(seed_key="initial_path.seed"), "seed_key: needs seeds")

    def test_keep_and_figures(self):
        self.check(self.spec(keep=["plan.csv"]), "keep: must include summary.json")
        self.check(self.spec(keep=["summary.json", "x.csv"]), "keep[1]: 'x.csv' is not a relay_plan output")
        self.check(self.spec(figures=[{"file": "a.png", "x": "horizon_s"}]),
                   "figures[0].x: 'horizon_s' is not a swept parameter")
        self.check(self.spec(grid={"horizon_s": [1]}, figures=[{"file": "a.png", "x": "horizon_s", "y": "feasible"}]),
                   "figures[0].y: 'feasible' is not a numeric results column")
        self.check(self.spec(grid={"horizon_s": [1]}, figures=[{"file": "../a.png", "x": "horizon_s"}]),
                   "figures[0].file: must be a file name")
        self.check(self.spec(grid={"horizon_s": [1]}, figures=[{"file": "a.png", "x": "horizon_s", "colour": 1}]),
                   "figures[0].colour: unknown key")

    def test_duplicate_jobs(self):
        self.check(self.spec(grid={"horizon_s": [40, 40]}), "two jobs have the same inputs")

    def test_starts(self):
        self.check(self.spec(starts=0), "starts: must be an integer in [1, 16]")


class Cli(SpecBase):
    """The program itself: a bad spec is one line on stderr and exit 2, never a traceback."""

    def run_cli(self, *args):
        return subprocess.run(["/usr/bin/python3", sweep_junit.RELAY_SWEEP, *args],
                              capture_output=True, text=True, timeout=60)

    def write(self, name, text):
        p = os.path.join(self.tmp, name)
        with open(p, "w") as fh:
            fh.write(text)
        return p

    def test_bad_specs_exit_2_with_one_line(self):
        fake = self.write("relay_plan", "#!/bin/sh\nexit 0\n")
        os.chmod(fake, 0o755)
        cases = {
            "unknown.yaml": ("base: scene.yaml\nmodez: [ao]\n", "modez: unknown key"),
            "zip.yaml": ("base: scene.yaml\nzip: {horizon_s: [1, 2], slot_s: [1]}\n", "zip: lists of unequal length"),
            "step.yaml": ("base: scene.yaml\ngrid: {horizon_s: {from: 1, to: 5, step: 0}}\n", "grid.horizon_s.step: must not be 0"),
            "empty.yaml": ("base: scene.yaml\ngrid: {horizon_s: []}\n", "grid.horizon_s: empty list"),
            "syntax.yaml": ("base: scene.yaml\ngrid: {horizon_s: [1, 2\n", "not valid YAML"),
            "dup.yaml": ("base: scene.yaml\nbase: scene.yaml\n", "duplicate key 'base'"),
            "list.yaml": ("- 1\n- 2\n", "the spec must be a YAML mapping"),
        }
        for name, (text, want) in cases.items():
            with self.subTest(spec=name):
                p = self.write(name, text)
                r = self.run_cli("plan", p, "--out", os.path.join(self.tmp, "out"), "--relay-plan", fake)
                self.assertEqual(r.returncode, 2, r.stderr)
                self.assertNotIn("Traceback", r.stderr)
                lines = r.stderr.strip().splitlines()
                self.assertEqual(len(lines), 1, r.stderr)
                self.assertTrue(lines[0].startswith(f"relay_sweep: error: {p}: "), lines[0])
                self.assertIn(want, lines[0])

    def test_usage_errors_exit_2(self):
        for args, want in [(["plan"], "required"), (["run", self.tmp], "not a sweep directory"),
                           (["frobnicate"], "invalid choice"),
                           (["plan", EXAMPLE, "--out", self.tmp, "--relay-plan", "/nonexistent/relay_plan"],
                            "--relay-plan: not an executable file")]:
            with self.subTest(args=args):
                r = self.run_cli(*args)
                self.assertEqual(r.returncode, 2, r.stderr)
                self.assertNotIn("Traceback", r.stderr)
                self.assertIn(want, r.stderr)


if __name__ == "__main__":
    sys.exit(sweep_junit.main("sweep_spec", sys.modules[__name__]))
