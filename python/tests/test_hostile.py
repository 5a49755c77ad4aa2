"""The Python surfaces under hostile input (the environments, the exported controller, the taper):
a success carries finite values, anything else is refused naming the argument as written."""
import os
import shutil
import subprocess
import tempfile

import numpy as np
import pytest

import hyperarm as ha


def small(*sets):
    return ha.load_config(None, ["simulation.N=16", *sets])


def test_environment_results_stay_finite_and_arguments_are_checked():
    env = ha.ArmEnv(small(), torque_limit=1e200)
    env.reset(seed=0)
    _, reward, terminated, _, _ = env.step(np.array([1e200]))
    assert np.isfinite(reward) and terminated  # the cost overflows: the divergence's reward, ended
    env.reset(seed=2**63)  # any 64-bit seed
    env.reset(seed=2**64 - 1)
    with pytest.raises(ValueError, match=r"seed must be in \[0, 2\*\*64\)"):
        env.reset(seed=2**64)
    with pytest.raises(ValueError, match=r"q0\[0\]\[0\] = 1e\+300 is beyond max_angle = 1000"):
        env.reset(options={"q0": [[1e300] * 17]})
    for bad in (np.array([1 + 2j]), np.array(["1.5"]), np.array([object()])):
        with pytest.raises(ValueError, match="action must be an array of real numbers"):
            env.step(bad)
    long = ha.ArmEnv(small(), episode_steps=3 * 10**9)  # inside the documented range
    assert long.episode_steps == 3 * 10**9
    with pytest.raises(IndexError, match=r"segment index -1 is outside \[0, 1\)"):
        env.arm.state(-1)
    with pytest.raises(IndexError, match=r"environment index -1 is outside \[0, 2\)"):
        ha.VectorArmEnv(small(), num_envs=2).env(-1)


def test_the_controller_state_holds_the_last_torque_on_a_reading_that_is_not_finite():
    loop = ha.ClosedLoop(small().segment)
    c = ha.export_controller(loop, delay_samples=1)
    s = ha.ControllerState(c)
    first = s.step([0.1, 0.2])
    assert first == pytest.approx(np.clip(c.tau_ref, -c.tau_max, c.tau_max))  # delayed: reset's torque
    second = s.step([0.1, 0.25])
    x = s.state.copy()
    for bad in ([np.nan, 0.2], [0.1, np.inf], [-np.inf, np.nan]):
        assert s.step(bad) == second  # held
        assert np.array_equal(s.state, x)  # kept
    assert s.rejected == 3
    with pytest.raises(ValueError, match="u must hold the controller's 2 readings, got 3"):
        s.step([0.0, 0.0, 0.0])


@pytest.mark.skipif(shutil.which("cc") is None, reason="no C compiler")
def test_generated_code_compiles_whatever_its_provenance_and_matches_the_controller_state():
    loop = ha.ClosedLoop(small().segment)
    c = ha.export_controller(loop, sample_period=1e-3)
    for name in ("int", "main", "_Reserved", "__x", "3d"):
        with pytest.raises(ValueError, match="generate_c: name"):
            ha.generate_c(c, name=name)
    header, source = ha.generate_c(c, provenance="*/ #error /* a\nline\x07", name="ctl")
    readings = [(0.3, 0.1), (np.nan, 0.1), (0.2, np.inf), (0.25, 0.05), (-np.inf, 0.0), (0.1, 0.1)]
    d = tempfile.mkdtemp()
    try:
        with open(os.path.join(d, "ctl.h"), "w") as f:
            f.write(header)
        with open(os.path.join(d, "ctl.c"), "w") as f:
            f.write(source)
        rows = ", ".join("{%r, %r}" % tuple(float(v) if np.isfinite(v) else 0.0 for v in u) for u in readings)
        flags = ", ".join("{%d, %d}" % tuple(0 if np.isfinite(v) else (1 if np.isnan(v) else 2 if v > 0 else 3)
                                             for v in u) for u in readings)
        with open(os.path.join(d, "main.c"), "w") as f:
            f.write('#include <stdio.h>\n#include <math.h>\n#include "ctl.h"\n'
                    "int main(void) { ctl c; ctl_real u[2], tau; int k, j, r;\n"
                    "  const double v[%d][2] = {%s}; const int w[%d][2] = {%s};\n"
                    "  ctl_init(&c);\n"
                    "  for (k = 0; k < %d; ++k) { for (j = 0; j < 2; ++j)\n"
                    "      u[j] = w[k][j] == 1 ? NAN : w[k][j] == 2 ? INFINITY : w[k][j] == 3 ? -INFINITY : v[k][j];\n"
                    "    r = ctl_step(&c, u, &tau); printf(\"%%d %%.17g\\n\", r, (double)tau); }\n"
                    "  printf(\"%%ld\\n\", c.rejected); return 0; }\n"
                    % (len(readings), rows, len(readings), flags, len(readings)))
        exe = os.path.join(d, "ctl")
        subprocess.run(["cc", "-std=c99", "-Wall", "-Wextra", "-Werror", "-pedantic", "-o", exe,
                        os.path.join(d, "main.c"), os.path.join(d, "ctl.c")], check=True)
        out = subprocess.run([exe], capture_output=True, text=True, check=True).stdout.split("\n")
    finally:
        shutil.rmtree(d)
    s = ha.ControllerState(c)
    for u, line in zip(readings, out):
        code, tau = line.split()
        assert int(code) == (0 if all(np.isfinite(u)) else 1)
        assert float(tau) == pytest.approx(s.step(list(u)), rel=1e-12, abs=1e-12)
    assert int(out[len(readings)]) == s.rejected == 3


def test_taper_keys_the_law_does_not_read_are_refused():
    for law, key, value in (("cone", "stiffness", [-1.0, 2.0]), ("polynomial", "positions", [0.0, 1.0]),
                            ("table", "radius_ratio", 3.0), ("uniform", "fit_degree", 3)):
        with pytest.raises(ValueError, match="taper.%s is not read by taper.law = %s" % (key, law)):
            ha.load_config(None, ["taper.law=" + law, "taper.%s=%s" % (key, ",".join(map(str, np.atleast_1d(value))))])
