#!/usr/bin/python3
# (Debian's python3: a pyenv/venv python3 on PATH lacks rospy.)
"""rostest client (readme_example.test).

- The README's `rosservice call /uav_relay_planner/plan_relay '...'` example, with the request read
  from test/ros/readme_request.yaml, is in README.md verbatim; that line, read from README.md, run
  through bash as a user pastes it, answers success with a feasible plan (issue 17: nested double
  quotes broke it in bash, which a test passing the request as one argument could not see).
- planner_node refuses to start on invalid parameters, with a fatal message naming the field.
- Parameter hygiene (issue 12): a planner.launch after a launch that left no-fly zones on the
  parameter server plans without them (clear_params), says so in its start-up log, and a
  `rosparam set` applies to the next request.
"""
import os
import re
import signal
import subprocess
import time
import unittest

import rospkg
import rospy
import rostest
import yaml

PKG = "uav_relay_planner"
SERVICE = "/uav_relay_planner/plan_relay"


def package_dir():
    return rospkg.RosPack().get_path(PKG)


def tool_env():
    """The environment for the ROS command-line tools. `catkin_make run_tests` runs tests with the
    build space's environment, whose PYTHONPATH lacks the devel space, so `rosservice` could not
    import this package's generated srv module; add <prefix>/lib/python3/dist-packages for every
    CMAKE_PREFIX_PATH entry that has it."""
    env = dict(os.environ)
    extra = []
    for prefix in env.get("CMAKE_PREFIX_PATH", "").split(os.pathsep):
        d = os.path.join(prefix, "lib", "python3", "dist-packages")
        if prefix and os.path.isdir(os.path.join(d, PKG)):
            extra.append(d)
    env["PYTHONPATH"] = os.pathsep.join(extra + [p for p in env.get("PYTHONPATH", "").split(os.pathsep) if p])
    return env


def readme_request():
    with open(os.path.join(package_dir(), "test", "ros", "readme_request.yaml")) as f:
        return f.read().strip()


def readme_command_line():
    """The README's `rosservice call <SERVICE> ...` line, as it stands in a ```bash block."""
    with open(os.path.join(package_dir(), "README.md")) as f:
        readme = f.read()
    in_bash = False
    for line in readme.splitlines():
        if line.startswith("```"):
            in_bash = line.strip() == "```bash"
        elif in_bash and line.startswith("rosservice call %s " % SERVICE):
            return line
    return None


class ReadmeExample(unittest.TestCase):
    def test_readme_documents_the_request(self):
        command = "rosservice call %s '%s'" % (SERVICE, readme_request())
        self.assertEqual(readme_command_line(), command, "README.md must show this exact command in a bash block")

    def test_readme_request_plans(self):
        rospy.wait_for_service(SERVICE, timeout=60)
        line = readme_command_line()
        self.assertIsNotNone(line, "README.md has no rosservice call line in a bash block")
        # Exactly as pasted into bash: bash does the quoting, not this test.
        out = subprocess.run(["bash", "-c", line], capture_output=True, text=True, timeout=150, env=tool_env())
        self.assertEqual(out.returncode, 0, out.stderr)
        res = yaml.safe_load(out.stdout)
        self.assertIs(res["success"], True, res.get("message"))
        plan = res["plan"]
        self.assertIs(plan["feasible"], True)
        self.assertEqual(plan["mode"], "best")  # the node's default mode
        self.assertEqual(len(plan["positions"]), 25)  # 100 s in slots of 4 s
        self.assertEqual(len(plan["relay_power_w"]), 25)
        self.assertEqual(plan["positions"][0]["z"], 100.0)
        self.assertGreater(plan["avg_secrecy_rate_bps_hz"], res["history"][0]["avg_secrecy_rate_bps_hz"])
        self.assertEqual(res["history"][0]["stage"], "initial")
        self.assertTrue(res["message"].startswith(plan["status"]), res["message"])

        # The README's example output is this run's (scripts/readme_example regenerates it).
        with open(os.path.join(package_dir(), "README.md")) as f:
            readme = f.read()
        block = readme[readme.index("<!-- readme_example:begin -->"):readme.index("<!-- readme_example:end -->")]

        def shown(key):
            m = re.search(r"^  %s: (.*)$" % key, block, re.M)
            self.assertIsNotNone(m, "README example lacks plan.%s" % key)
            return yaml.safe_load(m.group(1))

        hint = "; run bash scripts/readme_example"
        # Every field the node returns is shown (issue 20: fields added since were missing while
        # only the numbers were compared): the plan's at two spaces, a history row's at four.
        missing = [k for k in plan if not re.search(r"^  %s: " % re.escape(k), block, re.M)]
        self.assertEqual(missing, [], "README example lacks plan fields the node returns" + hint)
        missing = [k for k in res["history"][0] if not re.search(r"^    %s: " % re.escape(k), block, re.M)]
        self.assertEqual(missing, [], "README example lacks history fields the node returns" + hint)
        missing = [k for k in res if not re.search(r"^%s: " % re.escape(k), block, re.M)]
        self.assertEqual(missing, [], "README example lacks response fields" + hint)
        self.assertEqual(shown("status"), plan["status"], "README example status drifted" + hint)
        self.assertEqual(shown("iterations"), plan["iterations"], "README example outer iterations drifted" + hint)
        self.assertEqual(shown("ipopt_iterations"), plan["ipopt_iterations"],
                         "README example Ipopt iterations drifted" + hint)
        self.assertAlmostEqual(shown("avg_secrecy_rate_bps_hz"), plan["avg_secrecy_rate_bps_hz"], delta=1e-6,
                               msg="README example secrecy rate drifted" + hint)
        self.assertEqual(len(re.findall(r"^  - $", block, re.M)) >= 2, True)

    def test_invalid_parameters_refuse_to_start(self):
        name = "/bad_planner"
        scene = {"alice": [0.0, 0.0, 0.0], "bob": [2000.0, 0.0, 0.0], "eves": [[1000.0, 100.0, 0.0]]}
        rospy.set_param(name + "/scenario", dict(scene, slot_s=-1.0))
        try:
            out = subprocess.run(["rosrun", PKG, "planner_node", "__name:=bad_planner"], capture_output=True,
                                 text=True, timeout=30, env=tool_env())
        finally:
            rospy.delete_param(name)
        self.assertNotEqual(out.returncode, 0)
        text = out.stdout + out.stderr
        self.assertIn("invalid parameters", text)
        self.assertIn("slot_s", text)

        rospy.set_param(name + "/mode", "warp")
        try:
            out = subprocess.run(["rosrun", PKG, "planner_node", "__name:=bad_planner"], capture_output=True,
                                 text=True, timeout=30, env=tool_env())
        finally:
            rospy.delete_param(name)
        self.assertNotEqual(out.returncode, 0)
        self.assertIn("mode", out.stdout + out.stderr)


    def test_stale_parameters_are_cleared_and_parameters_reread(self):
        # What `demo.launch no_fly_zones:=true` leaves behind, in a namespace of its own (the
        # rostest's planner is /uav_relay_planner).
        ns = "/hygiene"
        node = ns + "/uav_relay_planner"
        rospy.set_param(node + "/scenario/no_fly_zones", [{"center": [1000.0, 0.0], "radius_m": 150.0}])
        rospy.set_param(node + "/scenario/clearance_m", 20.0)
        env = tool_env()
        env["ROS_NAMESPACE"] = ns
        paper = "scenario:=" + os.path.join(package_dir(), "config", "paper.yaml")  # the counts below are the paper's
        launch = subprocess.Popen(["roslaunch", "--wait", PKG, "planner.launch", paper], stdout=subprocess.PIPE,
                                  stderr=subprocess.STDOUT, text=True, env=env, start_new_session=True)
        try:
            service = node + "/plan_relay"
            rospy.wait_for_service(service, timeout=60)
            self.assertFalse(rospy.has_param(node + "/scenario/no_fly_zones"),
                             "planner.launch kept the no-fly zones of an earlier launch")
            out = subprocess.run(["rosservice", "call", service, readme_request()], capture_output=True, text=True,
                                 timeout=150, env=tool_env())
            self.assertEqual(out.returncode, 0, out.stderr)
            plan = yaml.safe_load(out.stdout)["plan"]
            self.assertEqual(plan["no_fly_zones"], [], "planned around zones nobody asked for")
            self.assertEqual(plan["clearance_m"], 0.0)
            self.assertEqual(len(plan["positions"]), 25)

            # Parameters are re-read for every request.
            rospy.set_param(node + "/scenario/slot_s", 5.0)
            req = readme_request().replace(', overrides: ["slot_s: 4"]', "")
            out = subprocess.run(["rosservice", "call", service, req], capture_output=True, text=True, timeout=150,
                                 env=tool_env())
            self.assertEqual(out.returncode, 0, out.stderr)
            self.assertEqual(len(yaml.safe_load(out.stdout)["plan"]["positions"]), 20, "rosparam set was ignored")
        finally:
            os.killpg(launch.pid, signal.SIGINT)
            try:
                log, _ = launch.communicate(timeout=30)
            except subprocess.TimeoutExpired:
                os.killpg(launch.pid, signal.SIGKILL)
                log, _ = launch.communicate()
            rospy.delete_param(ns)
        # The start-up line lists what a request gets by default.
        self.assertIn("planner defaults", log)
        self.assertIn("0 no-fly zone(s)", log)


if __name__ == "__main__":
    rospy.init_node("readme_example_test")
    rostest.rosrun(PKG, "readme_example", ReadmeExample)
