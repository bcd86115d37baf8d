#!/usr/bin/env python3
"""Reference CartPole environment for hydra-exp's external-simulator protocol.

Python standard library only. It repeats src/domains/cartpole/{numeric,dynamics,env}.rs
operation for operation (same constants written as the same decimal literals, same order
of IEEE operations, no math.sin/cos/log: they differ from Rust's in the last bit on some
platforms), so its episodes equal the built-in simulator's bit for bit, and it speaks the
JSON-lines protocol of docs/domains.md on stdin/stdout.

Usage: cartpole_env.py --preset domains/cartpole/fidelity/medium.yaml
Test hooks (used by tests/integration/cartpole.rs): --fail-after N (exit 3 after N steps),
--hang-after N (stop answering after N steps), --garbage-after N (print junk after N steps).
"""

import json
import math
import sys
import time

MASK = (1 << 64) - 1

FRAC_PI_2_HI = 1.5707963267341256
FRAC_PI_2_LO = 6.077100506506192e-11
FRAC_2_PI = 0.6366197723675814
LN2_HI = 6.931471803691238e-1
LN2_LO = 1.9082149292705877e-10
SQRT_2 = 1.4142135623730951
PI = 3.141592653589793


def sin_kernel(r):
    s = r * r
    p = -1.0 / 121645100408832000.0
    p = 1.0 / 355687428096000.0 + s * p
    p = -1.0 / 1307674368000.0 + s * p
    p = 1.0 / 6227020800.0 + s * p
    p = -1.0 / 39916800.0 + s * p
    p = 1.0 / 362880.0 + s * p
    p = -1.0 / 5040.0 + s * p
    p = 1.0 / 120.0 + s * p
    p = -1.0 / 6.0 + s * p
    return r + r * s * p


def cos_kernel(r):
    s = r * r
    p = -1.0 / 6402373705728000.0
    p = 1.0 / 20922789888000.0 + s * p
    p = -1.0 / 87178291200.0 + s * p
    p = 1.0 / 479001600.0 + s * p
    p = -1.0 / 3628800.0 + s * p
    p = 1.0 / 40320.0 + s * p
    p = -1.0 / 720.0 + s * p
    p = 1.0 / 24.0 + s * p
    p = -0.5 + s * p
    return 1.0 + s * p


def sin_cos(x):
    if not math.isfinite(x):
        return (math.nan, math.nan)
    k = float(math.floor(x * FRAC_2_PI + 0.5))
    r = (x - k * FRAC_PI_2_HI) - k * FRAC_PI_2_LO
    s, c = sin_kernel(r), cos_kernel(r)
    q = k - 4.0 * float(math.floor(k / 4.0))
    if q == 0.0:
        return (s, c)
    if q == 1.0:
        return (c, -s)
    if q == 2.0:
        return (-s, -c)
    return (-c, s)


def ln(x):
    if not (math.isfinite(x) and x >= 2.2250738585072014e-308):
        return math.nan
    m, e = math.frexp(x)  # x = m * 2**e, m in [0.5, 1): exact
    m *= 2.0
    e -= 1
    if m > SQRT_2:
        m *= 0.5
        e += 1
    s = (m - 1.0) / (m + 1.0)
    z = s * s
    p = 2.0 / 25.0
    for d in (23.0, 21.0, 19.0, 17.0, 15.0, 13.0, 11.0, 9.0, 7.0, 5.0, 3.0):
        p = 2.0 / d + z * p
    p = 2.0 + z * p
    ef = float(e)
    return ef * LN2_HI + (s * p + ef * LN2_LO)


def mix(z):
    z = ((z ^ (z >> 30)) * 0xBF58476D1CE4E5B9) & MASK
    z = ((z ^ (z >> 27)) * 0x94D049BB133111EB) & MASK
    return z ^ (z >> 31)


STREAM_RESET = 1
STREAM_SENSOR = 2


class SplitMix64:
    def __init__(self, seed, stream):
        self.state = mix((seed + mix(stream)) & MASK)

    def next_u64(self):
        self.state = (self.state + 0x9E3779B97F4A7C15) & MASK
        return mix(self.state)

    def uniform(self):
        return float(self.next_u64() >> 11) * (1.0 / 9007199254740992.0)

    def standard_normal(self):
        u1 = self.uniform()
        u2 = self.uniform()
        return math.sqrt(-2.0 * ln(1.0 - u1)) * sin_cos(6.283185307179586 * u2)[1]


def accelerations(p, s, force):
    x, x_dot, theta, theta_dot = s
    sintheta, costheta = sin_cos(theta)
    total_mass = p["masspole"] + p["masscart"]
    polemass_length = p["masspole"] * p["length"]
    temp = (force - p["friction"] * x_dot
            + polemass_length * (theta_dot * theta_dot) * sintheta) / total_mass
    thetaacc = (p["gravity"] * sintheta - costheta * temp) / (
        p["length"] * (4.0 / 3.0 - p["masspole"] * (costheta * costheta) / total_mass))
    xacc = temp - polemass_length * thetaacc * costheta / total_mass
    return xacc, thetaacc


def derivative(p, s, force):
    xacc, thetaacc = accelerations(p, s, force)
    return (s[1], xacc, s[3], thetaacc)


def plus(s, h, d):
    return tuple(s[i] + h * d[i] for i in range(4))


def euler_step(p, s, force, tau):
    return plus(s, tau, derivative(p, s, force))


def rk4_step(p, s, force, tau):
    half = tau * 0.5
    k1 = derivative(p, s, force)
    k2 = derivative(p, plus(s, half, k1), force)
    k3 = derivative(p, plus(s, half, k2), force)
    k4 = derivative(p, plus(s, tau, k3), force)
    avg = tuple(k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i] for i in range(4))
    return plus(s, tau / 6.0, avg)


def parse_value(text):
    text = text.strip()
    if text.startswith("[") and text.endswith("]"):
        return [float(v) for v in text[1:-1].split(",") if v.strip()]
    try:
        return float(text)
    except ValueError:
        return text


def load_preset(path):
    """The subset of YAML the preset files use: `key: value` at the top level and one
    level of `section:` nesting, `#` comments, numbers, words and `[a, b]` lists."""
    preset, section = {}, None
    with open(path, encoding="utf-8") as f:
        for raw in f:
            line = raw.split("#", 1)[0].rstrip()
            if not line.strip():
                continue
            key, _, value = line.strip().partition(":")
            if line[0] != " ":
                if value.strip():
                    preset[key] = parse_value(value)
                    section = None
                else:
                    section = preset.setdefault(key, {})
            elif section is not None:
                section[key] = parse_value(value)
            else:
                raise ValueError(f"{path}: indented line outside a section: {raw!r}")
    return preset


class CartPole:
    def __init__(self, preset):
        self.preset = preset
        lim = preset["limits"]
        self.theta_limit = lim["theta_deg"] * 2.0 * PI / 360.0
        self.x_limit = lim["x"]
        self.running = False

    def observe(self, s):
        v = list(s)
        sensor = self.preset["sensor"]
        for i in range(4):
            sd = sensor["noise_sd"][i]
            if sd > 0.0:
                v[i] += sd * self.sensor.standard_normal()
            q = sensor["quantum"][i]
            if q > 0.0:
                v[i] = q * float(math.floor(v[i] / q + 0.5))
        return v

    def reset(self, seed, novelty):
        self.physics = dict(self.preset["physics"])
        for name, value in novelty.items():
            if name not in self.physics:
                raise ValueError(f"unknown constant {name!r}")
            self.physics[name] = float(value)
        init = SplitMix64(seed, STREAM_RESET)
        b = self.preset["reset"]["bound"]
        self.state = tuple(-b + (b - -b) * init.uniform() for _ in range(4))
        self.sensor = SplitMix64(seed, STREAM_SENSOR)
        self.pending = [0.0] * int(self.preset["actuation"]["delay_steps"])
        self.steps = 0
        self.running = True
        return self.observe(self.state)

    def step(self, action):
        if not self.running:
            raise ValueError("no episode is running")
        fm = self.physics["force_mag"]
        self.pending.append(fm if action == 1 else -fm)
        force = self.pending.pop(0)
        tau = self.preset["tau_s"]
        if self.preset["integrator"] == "rk4":
            self.state = rk4_step(self.physics, self.state, force, tau)
        else:
            self.state = euler_step(self.physics, self.state, force, tau)
        self.steps += 1
        x, _, theta, _ = self.state
        inside = -self.x_limit <= x <= self.x_limit and \
            -self.theta_limit <= theta <= self.theta_limit
        done = (not inside) or self.steps >= self.preset["max_steps"]
        self.running = not done
        return self.observe(self.state), done


def main(argv):
    args = dict(zip(argv[1::2], argv[2::2]))
    env = CartPole(load_preset(args["--preset"]))
    fail_after = int(args.get("--fail-after", -1))
    hang_after = int(args.get("--hang-after", -1))
    garbage_after = int(args.get("--garbage-after", -1))
    steps = 0
    for line in sys.stdin:
        try:
            msg = json.loads(line)
            if msg["op"] == "reset":
                obs, done = env.reset(int(msg["seed"]), msg.get("novelty", {})), False
            elif msg["op"] == "step":
                if steps == fail_after:
                    print("simulated crash mid-episode", file=sys.stderr)
                    sys.exit(3)
                if steps == hang_after:
                    while True:
                        time.sleep(3600)
                if steps == garbage_after:
                    print("this is not JSON", flush=True)
                    continue
                obs, done = env.step(int(msg["action"][0]))
                steps += 1
            else:
                raise ValueError(f"unknown op {msg['op']!r}")
            reply = {"obs": obs, "done": done}
        except (KeyError, ValueError, TypeError) as e:
            reply = {"error": str(e)}
        print(json.dumps(reply), flush=True)


if __name__ == "__main__":
    main(sys.argv)
