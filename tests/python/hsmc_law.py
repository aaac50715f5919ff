# hsmc's law (src/core/controllers/hsmc.cc with hierarchy.h, model.h, mathutil.h) written in
# Python, operation for operation, so that its time series equal the C++ law's bit for bit.
import math

import wmr

K_PI = 3.14159265358979323846


def wrap_angle(a):
    a = math.remainder(a, 2.0 * K_PI)
    return a + 2.0 * K_PI if a <= -K_PI else a


class PyHsmc(wmr.Controller):
    name = "pyhsmc"

    def reset(self, scenario):
        self.p = scenario["controllers"]["hsmc"]
        self.robot = scenario["robot"]
        self.uses_observer = self.p["use_observer"]
        self.s1 = self.s2 = 0.0

    def log_columns(self):
        return ("s1", "s2")

    def log_values(self):
        return (self.s1, self.s2)

    def sw(self, s):
        sw = self.p["switching"]
        if sw["type"] == "sign":
            return float((s > 0.0) - (s < 0.0))
        return math.tanh(s / sw["boundary"])

    def second_layer(self, theta_d, dtheta_d, g1, g2, sx, sy, ax, ay):
        q = self.p["second_layer"]
        e1, e2, de1, de2 = q["eta1"], q["eta2"], 0.0, 0.0
        if q["heading_aligned"]:
            eta = math.hypot(q["eta1"], q["eta2"])
            e1 = eta * math.cos(theta_d)
            e2 = eta * math.sin(theta_d)
            de1 = -e2 * dtheta_d
            de2 = e1 * dtheta_d
        s1 = e1 * sx + e2 * sy
        num = e1 * ax + e2 * ay - de1 * sx - de2 * sy - q["k1_s1"] * s1 - q["k2_s1"] * self.sw(s1)
        den = e1 * g1 + e2 * g2
        norm = math.hypot(e1, e2) * math.hypot(g1, g2)
        floor = q["min_denominator"] * norm
        if abs(den) < floor:
            den = -floor if den < 0 else floor
        return num / den, s1

    def compute(self, ctx):
        p, rb, s, r, dhat = self.p, self.robot, ctx.state, ctx.ref, ctx.dhat
        c, sn = math.cos(s.theta), math.sin(s.theta)
        v = s.xdot * c + s.ydot * sn
        rm = rb["wheel_radius"] * rb["mass"]
        f1, g1, f2, g2 = -s.thetadot * v * sn, c / rm, s.thetadot * v * c, sn / rm
        g_theta = rb["half_track"] / (rb["wheel_radius"] * rb["inertia"])
        e1x, e2x = s.x - r.x, s.xdot - r.dx
        e1y, e2y = s.y - r.y, s.ydot - r.dy
        sx, sy = e2x + p["c1"] * e1x, e2y + p["c4"] * e1y
        ax = r.ddx - f1 - dhat[0] - p["c1"] * e2x - p["kx"] * self.sw(sx)
        ay = r.ddy - f2 - dhat[1] - p["c4"] * e2y - p["ky"] * self.sw(sy)
        u1, self.s1 = self.second_layer(r.theta, r.dtheta, g1, g2, sx, sy, ax, ay)
        e1t, e2t = wrap_angle(s.theta - r.theta), s.thetadot - r.dtheta
        self.s2 = e2t + p["c7"] * e1t
        u2 = (r.ddtheta - dhat[2] - p["c7"] * e2t - p["k1_s2"] * self.s2 - p["k_theta"] * self.sw(self.s2)) / g_theta
        return u1, u2
