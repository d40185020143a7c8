"""relay_sweep's runners on config/sweeps/example.yaml (12 jobs, a few seconds with -j 2): the local
runner and GNU parallel give identical results; a run killed midway, rerun, runs only the missing
jobs; a failed job is listed with its exit code and message and does not stop the rest; the Slurm
array on a one-node cluster (scripts/slurm_local) matches the local run, or is skipped with the
reason when Slurm cannot be installed here.

    RELAY_PLAN=<devel>/relay_plan /usr/bin/python3 test/sweep/test_runners.py [--junit FILE]

SWEEP_SLURM_LOCAL=PATH runs another script in place of scripts/slurm_local (e.g. one that exits
77 after "slurm_local: SKIP: <reason>", to see the skipped case in the JUnit XML).
"""

import csv
import filecmp
import os
import shutil
import signal
import subprocess
import sys
import tempfile
import time
import unittest

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import sweep_junit  # noqa: E402

REPO = sweep_junit.REPO
EXAMPLE = os.path.join(REPO, "config", "sweeps", "example.yaml")
RELAY_PLAN = os.environ.get("RELAY_PLAN", "")
PY = "/usr/bin/python3"
SWEEP = [PY, sweep_junit.RELAY_SWEEP]


def sweep(*args, check=True, timeout=120):
    r = subprocess.run(SWEEP + list(args), capture_output=True, text=True, timeout=timeout,
                       stdin=subprocess.DEVNULL)
    if check and r.returncode != 0:
        raise AssertionError(f"relay_sweep {' '.join(args)}: exit {r.returncode}\n{r.stdout}\n{r.stderr}")
    return r


def results(d, drop=("solve_time_s",)):
    with open(os.path.join(d, "results.csv"), newline="") as fh:
        rows = list(csv.DictReader(fh))
    for r in rows:
        for k in drop:
            r.pop(k, None)
    return rows


def statuses(d):
    out = {}
    jobs = os.path.join(d, "jobs")
    for j in os.listdir(jobs):
        p = os.path.join(jobs, j, "status")
        if os.path.exists(p):
            with open(p) as fh:
                out[j] = fh.read()
    return out


def end_strays(d, timeout=10):
    """End this test's leftover relay_plan processes (found by the sweep dir in their command
    line), by pid."""
    t_end = time.monotonic() + timeout
    while True:
        pids = []
        for p in os.listdir("/proc"):
            if not p.isdigit():
                continue
            try:
                with open(f"/proc/{p}/cmdline", "rb") as fh:
                    cmd = fh.read().decode(errors="replace")
            except OSError:
                continue
            if d in cmd and int(p) != os.getpid():
                pids.append(int(p))
        if not pids:
            return
        if time.monotonic() > t_end:
            for p in pids:
                try:
                    os.kill(p, signal.SIGKILL)
                except ProcessLookupError:
                    pass
        time.sleep(0.1)


@unittest.skipUnless(RELAY_PLAN and os.access(RELAY_PLAN, os.X_OK), "RELAY_PLAN (a built relay_plan) not given")
class Runners(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.tmp = tempfile.mkdtemp(prefix="sweep_runners_")
        cls.local = os.path.join(cls.tmp, "local")
        sweep("plan", EXAMPLE, "--out", cls.local, "--relay-plan", RELAY_PLAN)
        t0 = time.monotonic()
        cls.local_run = sweep("run", cls.local, "-j", "2")
        cls.local_s = time.monotonic() - t0
        cls.local_collect = sweep("collect", cls.local)

    @classmethod
    def tearDownClass(cls):
        end_strays(cls.tmp)
        shutil.rmtree(cls.tmp, ignore_errors=True)

    def plan(self, name, spec=EXAMPLE):
        d = os.path.join(self.tmp, name)
        sweep("plan", spec, "--out", d, "--relay-plan", RELAY_PLAN)
        return d

    def assert_same_results(self, d, ref=None):
        ref = ref or self.local
        a, b = results(d), results(ref)
        self.assertEqual(len(a), 12)
        self.assertEqual(a, b, f"results.csv of {d} and {ref} differ (solve_time_s aside)")
        for row in a:
            for f in ("summary.json", "plan.csv"):
                pa = os.path.join(d, "jobs", row["job"], "out", f)
                pb = os.path.join(ref, "jobs", row["job"], "out", f)
                if f == "plan.csv":
                    self.assertTrue(filecmp.cmp(pa, pb, shallow=False), f"{row['job']}: {f} differs")
                else:
                    self.assertTrue(os.path.isfile(pa))

    def test_local_runner_writes_the_table_and_the_figure(self):
        self.assertIn("ran 12, skipped 0, failed 0", self.local_run.stdout)
        rows = results(self.local, drop=())
        self.assertEqual(len(rows), 12)
        with open(os.path.join(self.local, "results.csv")) as fh:
            header = fh.readline().strip().split(",")
        self.assertEqual(header, ["job", "exit_code", "mode", "horizon_s", "avg_secrecy_rate_bps_hz",
                                  "avg_guaranteed_secrecy_rate_bps_hz", "propulsion_energy_j", "feasible",
                                  "solve_time_s", "status", "message"])
        for r in rows:
            self.assertEqual(r["exit_code"], "0")
            self.assertEqual(r["feasible"], "1")
            self.assertEqual(r["status"], "converged")
            self.assertGreaterEqual(float(r["avg_secrecy_rate_bps_hz"]), 0)
            # the kept files only (history.csv, reference.csv and scenario.yaml are not in the spec's keep)
            out = os.path.join(self.local, "jobs", r["job"], "out")
            self.assertEqual(sorted(os.listdir(out)), ["plan.csv", "summary.json"])
        rate = {(r["mode"], r["horizon_s"]): float(r["avg_secrecy_rate_bps_hz"]) for r in rows}
        for T in ("40", "60", "80", "100"):
            self.assertGreater(rate[("ao", T)], rate[("static", T)])
        self.assertEqual(rate[("ferry", "40")], 0.0)  # the trip does not fit in 40 s
        png = os.path.join(self.local, "rate_vs_T.png")
        self.assertTrue(os.path.getsize(png) > 1000)
        with open(png, "rb") as fh:
            self.assertEqual(fh.read(8), b"\x89PNG\r\n\x1a\n")
        # every jobs.txt line runs as it is under sh -c, from any directory
        with open(os.path.join(self.local, "jobs.txt")) as fh:
            line = fh.readline().strip()
        out = os.path.join(self.tmp, "by_hand")
        line = line.rsplit("--out ", 1)[0] + "--out " + out
        subprocess.run(["sh", "-c", line], cwd="/", check=True, capture_output=True, timeout=60)
        self.assertTrue(filecmp.cmp(os.path.join(out, "plan.csv"),
                                    os.path.join(self.local, "jobs", rows[0]["job"], "out", "plan.csv"),
                                    shallow=False))

    def test_a_rerun_skips_complete_jobs(self):
        t0 = time.monotonic()
        r = sweep("run", self.local, "-j", "2")
        self.assertIn("ran 0, skipped 12, failed 0", r.stdout)
        self.assertLess(time.monotonic() - t0, max(5.0, self.local_s))

    def test_gnu_parallel_gives_identical_results(self):
        if not shutil.which("parallel"):
            self.fail("GNU parallel not installed (scripts/setup installs the Debian package parallel)")
        d = self.plan("parallel")
        printed = sweep("parallel", d, "-j", "2", "--sshlogin", ":", "--sshlogin", "2/node1").stdout.strip()
        self.assertIn(f"--joblog {d}/parallel.joblog", printed)
        self.assertIn("--resume-failed", printed)
        self.assertIn("--sshlogin : --sshlogin 2/node1", printed)
        self.assertIn(f"{d}/run_job.sh", printed)
        # the printed command is the one --run runs (here without --sshlogin)
        printed_local = sweep("parallel", d, "-j", "2").stdout.strip()
        r = subprocess.run(["sh", "-c", printed_local], capture_output=True, text=True, timeout=120,
                           stdin=subprocess.DEVNULL)
        self.assertEqual(r.returncode, 0, r.stderr)
        sweep("collect", d, "--no-figures")
        self.assertEqual({s.split("runner=")[1].split("\n")[0] for s in statuses(d).values()}, {"parallel"})
        self.assert_same_results(d)
        with open(os.path.join(d, "parallel.joblog")) as fh:
            self.assertEqual(len(fh.read().strip().splitlines()), 13)  # a header and 12 jobs
        # --run, and a rerun with the joblog: nothing left to do
        r = sweep("parallel", d, "-j", "2", "--run")
        self.assertIn("parallel --joblog", r.stdout)

    def kill_midway(self, d, argv, how):
        """Start a runner, wait until 3 jobs are complete, then end it (how: 'term' the runner,
        'kill' its whole process group, like a lost node). Returns the statuses left."""
        p = subprocess.Popen(argv, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL,
                             stdin=subprocess.DEVNULL, start_new_session=True)
        t_end = time.monotonic() + 60
        while len(statuses(d)) < 3 and time.monotonic() < t_end and p.poll() is None:
            time.sleep(0.05)
        if how == "term":
            p.send_signal(signal.SIGTERM)
        else:
            os.killpg(p.pid, signal.SIGKILL)
        p.wait(timeout=30)
        end_strays(d)  # a job of a killed group that outlived it (none expected) is ended too
        left = statuses(d)
        self.assertGreaterEqual(len(left), 3)
        self.assertLess(len(left), 12, "the runner finished before it could be killed")
        return left

    def check_only_missing_ran(self, d, before, rerun_output, expect_ran_line=True):
        after = statuses(d)
        self.assertEqual(len(after), 12)
        for j, s in before.items():
            self.assertEqual(after[j], s, f"job {j} was complete before the rerun and ran again")
        if expect_ran_line:
            self.assertIn(f"ran {12 - len(before)}, skipped {len(before)}, failed 0", rerun_output)
        sweep("collect", d, "--no-figures")
        self.assert_same_results(d)

    def test_local_run_killed_midway_reruns_only_the_missing_jobs(self):
        d = self.plan("killed_local")
        before = self.kill_midway(d, SWEEP + ["run", d, "-j", "2"], "term")
        st = sweep("status", d).stdout
        self.assertIn(f"{len(before)} complete", st)
        r = sweep("run", d, "-j", "2")
        self.check_only_missing_ran(d, before, r.stdout)

    def test_parallel_killed_midway_resumes_only_the_missing_jobs(self):
        if not shutil.which("parallel"):
            self.fail("GNU parallel not installed")
        d = self.plan("killed_parallel")
        before = self.kill_midway(d, SWEEP + ["parallel", d, "-j", "2", "--run"], "kill")
        # the rerun with GNU parallel itself (--resume-failed: the jobs in the joblog are not
        # started again; run_job.sh skips any other complete one)
        sweep("parallel", d, "-j", "2", "--run")
        self.check_only_missing_ran(d, before, "", expect_ran_line=False)
        # and the local runner agrees that nothing is missing
        self.assertIn("ran 0, skipped 12", sweep("run", d, "-j", "2").stdout)

    def test_a_failed_job_is_listed_and_does_not_stop_the_rest(self):
        spec = os.path.join(self.tmp, "failing.yaml")
        with open(spec, "w") as fh:
            fh.write(f"name: failing\nbase: {os.path.join(REPO, 'config', 'paper_free.yaml')}\n"
                     "set: {slot_s: 1}\ngrid: {horizon_s: [-5, 40, 60]}\nmodes: [static]\n")
        d = self.plan("failing", spec)
        r = sweep("run", d, "-j", "2", check=False)
        self.assertEqual(r.returncode, 1, r.stdout + r.stderr)
        self.assertIn("ran 3, skipped 0, failed 1", r.stdout)
        self.assertRegex(r.stdout, r"FAILED [0-9a-f]{16} exit 2: relay_plan: error: --set horizon_s: "
                         r"must be a finite number > 0 \(got -5\)")
        sweep("collect", d)
        rows = results(d, drop=())
        self.assertEqual([r["exit_code"] for r in rows], ["2", "0", "0"])
        self.assertEqual(rows[0]["status"], "failed")
        self.assertIn("must be a finite number > 0", rows[0]["message"])
        self.assertEqual(rows[1]["status"], "converged")
        # a rerun retries the failed job only
        r = sweep("run", d, "-j", "2", check=False)
        self.assertIn("ran 1, skipped 2, failed 1", r.stdout)

    def test_slurm_array_on_a_one_node_cluster(self):
        d = self.plan("slurm_script")
        r = sweep("slurm", d, "--chunk", "5", "--time", "00:05:00", "--sbatch-option=--account=x")
        with open(os.path.join(d, "sweep.sbatch")) as fh:
            text = fh.read()
        self.assertIn("#SBATCH --array=1-3\n", text)  # 12 jobs in chunks of 5
        self.assertIn("#SBATCH --time=00:05:00", text)
        self.assertIn("#SBATCH --account=x", text)
        self.assertIn("SLURM_ARRAY_TASK_ID", text)
        self.assertIn(f"sbatch {d}/sweep.sbatch", r.stdout)
        # the array script runs without Slurm too, given a task id (what sbatch does per task)
        for i in (1, 2, 3):
            subprocess.run(["sh", os.path.join(d, "sweep.sbatch")], env=dict(os.environ, SLURM_ARRAY_TASK_ID=str(i)),
                           check=True, capture_output=True, timeout=120)
        sweep("collect", d, "--no-figures")
        self.assert_same_results(d)
        # the real thing: scripts/slurm_local (skipped with its reason when Slurm is not here)
        slurm_local = os.environ.get("SWEEP_SLURM_LOCAL", os.path.join(REPO, "scripts", "slurm_local"))
        r = subprocess.run(["timeout", "-k", "10", "200", "bash", slurm_local,
                            "--compare", self.local, "--relay-plan", RELAY_PLAN],
                           capture_output=True, text=True, stdin=subprocess.DEVNULL)
        sys.stdout.write(r.stdout + r.stderr)
        if r.returncode == 77:
            reason = [l for l in r.stdout.splitlines() if "SKIP:" in l]
            self.skipTest(reason[-1].split("SKIP:", 1)[1].strip() if reason else "slurm_local skipped")
        self.assertEqual(r.returncode, 0, f"scripts/slurm_local failed:\n{r.stdout}\n{r.stderr}")
        self.assertIn("identical", r.stdout)


if __name__ == "__main__":
    sys.exit(sweep_junit.main("sweep_runners", sys.modules[__name__]))
