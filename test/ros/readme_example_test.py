#!/usr/bin/python3
# (Debian's python3: a pyenv/venv python3 on PATH lacks rospy.)
"""rostest client (readme_example.test).

- The README's `rosservice call /uav_relay_planner/plan "..."` example, with the request read from
  test/ros/readme_request.yaml, is in README.md verbatim and answers success with a feasible plan.
- planner_node refuses to start on invalid parameters, with a fatal message naming the field.
"""
import os
import subprocess
import unittest

import rospkg
import rospy
import rostest
import yaml

PKG = "uav_relay_planner"
SERVICE = "/uav_relay_planner/plan"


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


class ReadmeExample(unittest.TestCase):
    def test_readme_documents_the_request(self):
        with open(os.path.join(package_dir(), "README.md")) as f:
            readme = f.read()
        command = 'rosservice call %s "%s"' % (SERVICE, readme_request())
        self.assertIn(command, readme, "README.md must show this exact command")

    def test_readme_request_plans(self):
        rospy.wait_for_service(SERVICE, timeout=60)
        out = subprocess.run(["rosservice", "call", SERVICE, readme_request()], capture_output=True, text=True,
                             timeout=150, env=tool_env())
        self.assertEqual(out.returncode, 0, out.stderr)
        res = yaml.safe_load(out.stdout)
        self.assertIs(res["success"], True, res.get("message"))
        plan = res["plan"]
        self.assertIs(plan["feasible"], True)
        self.assertEqual(plan["mode"], "best")  # the default mode
        self.assertEqual(len(plan["positions"]), 25)  # 100 s in slots of 4 s
        self.assertEqual(len(plan["relay_power_w"]), 25)
        self.assertEqual(plan["positions"][0]["z"], 100.0)
        self.assertGreater(plan["avg_secrecy_rate_bps_hz"], res["history"][0]["avg_secrecy_rate_bps_hz"])
        self.assertEqual(res["history"][0]["stage"], "initial")
        self.assertTrue(res["message"].startswith(plan["status"]), res["message"])

    def test_invalid_parameters_refuse_to_start(self):
        name = "/bad_planner"
        rospy.set_param(name + "/scenario", {"slot_s": -1.0})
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


if __name__ == "__main__":
    rospy.init_node("readme_example_test")
    rostest.rosrun(PKG, "readme_example", ReadmeExample)
