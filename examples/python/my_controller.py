#!/usr/bin/env python3
"""A controller written in Python, compared with ahftsmc on both plants.

PdFeedforward is a PD law on the tracking error plus the reference acceleration as feedforward,
through the nominal model of eq. (5): the drive input u1 gives the desired acceleration along
the heading, the steer input u2 turns the robot toward the path tangent, corrected by the
lateral error (the robot cannot move sideways). It runs through the same runner as the C++
laws, on the analytic model and on MuJoCo, and takes part in wmr.compare like any of them.

    PYTHONPATH=build/python /usr/bin/python3 examples/python/my_controller.py [--out DIR]
    /usr/bin/python3 tools/evaluate.py examples/python/my_controller.py:PdFeedforward --out DIR   # its verdict
"""
import argparse
import math
import pathlib
import sys

ROOT = pathlib.Path(__file__).resolve().parents[2]
try:
    import wmr
except ImportError:  # run from a checkout: the module tools/setup.sh built
    sys.path.insert(0, str(ROOT / "build" / "python"))
    import wmr


class PdFeedforward(wmr.Controller):
    name = "pd_ff"
    kp, kd = 4.0, 4.0               # position [1/s^2], [1/s]
    kp_theta, kd_theta = 30.0, 10.0  # heading [1/s^2], [1/s]
    k_lateral = 3.0                  # [1/m] heading correction per metre of lateral error
    # the gains tools/evaluate.py searches (the box centred on these code defaults), set as attributes
    tuned = {"kp": kp, "kd": kd, "kp_theta": kp_theta, "kd_theta": kd_theta, "k_lateral": k_lateral}

    def reset(self, scenario):
        robot = scenario["robot"]
        self.rm = robot["wheel_radius"] * robot["mass"]                          # nominal, as the C++ laws
        self.rj_over_l = robot["wheel_radius"] * robot["inertia"] / robot["half_track"]
        self.lateral = 0.0

    def log_columns(self):
        return ("e_lateral",)

    def log_values(self):
        return (self.lateral,)

    def compute(self, ctx):
        s, r = ctx.state, ctx.ref
        (ex, ey, _), (vx, vy, _) = ctx.e1, ctx.e2
        # desired acceleration: feedforward plus PD; u1 delivers its component along the heading
        ax = r.ddx - self.kp * ex - self.kd * vx
        ay = r.ddy - self.kp * ey - self.kd * vy
        c, sn = math.cos(s.theta), math.sin(s.theta)
        u1 = self.rm * (ax * c + ay * sn)
        # steer toward the tangent, turned back toward the path by the lateral error
        self.lateral = -math.sin(r.theta) * ex + math.cos(r.theta) * ey
        heading = r.theta - math.atan(self.k_lateral * self.lateral)
        e_theta = math.remainder(s.theta - heading, 2 * math.pi)
        u2 = self.rj_over_l * (r.ddtheta - self.kp_theta * e_theta - self.kd_theta * (s.thetadot - r.dtheta))
        return u1, u2


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("configs", nargs="*", default=[ROOT / "configs/paper/line.yaml", ROOT / "configs/paper/sine.yaml"])
    ap.add_argument("--out", help="also write the compare directory (as `wmr compare --out`)")
    ap.add_argument("--force", action="store_true", help="replace an earlier --out")
    a = ap.parse_args()
    cmp = wmr.compare(a.configs, controllers=["ahftsmc", PdFeedforward], plants=["analytic", "mujoco"],
                      out=a.out, force=a.force)
    print(cmp.table())
    for r in cmp.runs:
        if not r.complete:
            print(f"{r.scenario.name} {r.plant} {r.controller}: stopped at t = {r.failure_time} s: {r.failure}")
    print(f"{len(cmp.runs)} runs in {cmp.wall_time:.2f} s" + (f" -> {a.out}" if a.out else ""))
    return 0 if all(r.complete for r in cmp.runs) else 1


if __name__ == "__main__":
    sys.exit(main())
