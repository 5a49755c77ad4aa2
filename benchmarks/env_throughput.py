"""Throughput and accuracy of the environments (hyperarm.ArmEnv, VectorArmEnv) against a numpy
explicit finite-difference environment of the same arm, written the way PDE-control gyms write
their simulators (an explicit step in numpy per sample period, the sensors read from the state).

    PYTHONPATH=build/python python3 benchmarks/env_throughput.py [--repeat 5]

Rows (medians of --repeat runs, wall time, this process):
- ArmEnv.step at N = 64, observe='sensors', zero torque, episodes of 500 periods (T = 0.01 s) with
  the resets counted: steps per second on one core;
- the numpy peer at N = 64 on the same episodes, and the ratio;
- ArmEnv(plant='rod').step: the same environment on the planar rod (rod.* defaults, 40 elements);
- VectorArmEnv of 256 arms at N = 32 on one and on two threads: arm-steps per second;
- the accuracy of the step: the tip angle over 2 s under the same held torques (a sine about the
  steady torque), against the same arm on a grid 8 times finer integrated with 64 steps per
  period (the exact scheme's stand-in: its own error is far below the ones reported), for
  hyperarm's step (Crank-Nicolson, one step per period; the error split into its time and space
  parts) and for the numpy peer (central differences, the largest stable step dividing T).
"""
import argparse
import math
import statistics
import time

import numpy as np

import hyperarm as ha

T = 0.01
EPISODE = 500


class NumpyArmEnv:
    """The plant q_tt = a q_ss + b q_t + c q, q_s(0) = 0, q_s(l) = d tau, by central differences
    in space and time (ghost nodes at both ends), in numpy; the observation is (y0, yl)."""

    def __init__(self, plant, N, q0, episode_steps=EPISODE, sample_period=T):
        self.p, self.N, self.q0 = plant, N, np.asarray(q0, dtype=float)
        self.h = plant.l / N
        self.m = max(1, math.ceil(sample_period / (0.9 * self.h / math.sqrt(plant.a))))
        self.dt = sample_period / self.m
        self.episode_steps = episode_steps

    def reset(self):
        self.q = self.q0.copy()
        self.q_old = self.q0.copy()  # at rest
        self.k = 0
        return np.array([self.q[0], self.q[-1]])

    def step(self, tau):
        p, h, dt = self.p, self.h, self.dt
        r = p.a * dt * dt / (h * h)
        for _ in range(self.m):
            g0 = self.q[1]  # q_s(0) = 0
            gl = self.q[-2] + 2.0 * h * p.d * float(tau[0])  # q_s(l) = d tau
            ext = np.concatenate(([g0], self.q, [gl]))
            lap = ext[2:] - 2.0 * self.q + ext[:-2]
            new = 2.0 * self.q - self.q_old + r * lap + dt * dt * p.c * self.q + p.b * dt * (self.q - self.q_old)
            self.q_old, self.q = self.q, new
        self.k += 1
        obs = np.array([self.q[0], self.q[-1]])
        reward = -float(np.sum(self.q * self.q)) * h * T
        return obs, reward, False, self.k >= self.episode_steps, {}


def median_rate(run, repeat):
    rates = []
    for _ in range(repeat):
        t0 = time.perf_counter()
        n = run()
        rates.append(n / (time.perf_counter() - t0))
    return statistics.median(rates)


def env_rate(env, episodes=6):
    def run():
        zero = np.zeros(env.action_space.shape)
        n = 0
        for e in range(episodes):
            env.reset(seed=e)
            done = False
            while not done:
                _, _, te, tr, _ = env.step(zero)
                done = te or tr
                n += 1
        return n
    return run


def peer_rate(peer, episodes=6):
    def run():
        zero = np.zeros(1)
        n = 0
        for _ in range(episodes):
            peer.reset()
            done = False
            while not done:
                _, _, _, done, _ = peer.step(zero)
                n += 1
        return n
    return run


def vector_rate(vec, steps=EPISODE):
    def run():
        vec.reset(seed=0)
        zero = np.zeros(vec.action_space.shape)
        for _ in range(steps):
            vec.step(zero)
        return steps * vec.num_envs
    return run


def torques(steps):
    """The held torque of the accuracy runs: the steady torque plus a slow sine."""
    tau_r = ha.ClosedLoop(ha.load_config(None, ["simulation.N=32"]).segment).reference_torque
    return tau_r + 0.5 * np.sin(3.0 * T * np.arange(steps))


def arm_tip(N, tau, dt=None):
    """The tip angle at the sample times of hyperarm's arm (plant + observer) under the torques
    tau held over each period, dt steps inside a period (None = T, the environments' step)."""
    sc = ha.load_config(None, ["simulation.N=%d" % N])
    arm = ha.ArmSimulation(sc.segment, sample_period=T, dt=dt or 0.0)
    arm.reset(0)
    tips = []
    for u in tau:
        arm.step([u])
        tips.append(arm.state(0)[-1])
    return np.array(tips), sc, arm


def peer_tip(N, tau):
    _, sc, arm = arm_tip(N, tau[:1])
    arm.reset(0)
    peer = NumpyArmEnv(sc.segment.plant, N, arm.state(0))
    peer.reset()
    tips = []
    for u in tau:
        peer.step(np.array([u]))
        tips.append(peer.q[-1])
    return np.array(tips), peer


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--repeat", type=int, default=5)
    args = ap.parse_args()
    sc64 = ha.load_config(None, ["simulation.N=64"])
    env = ha.ArmEnv(sc64, observe="sensors", episode_steps=EPISODE, sample_period=T)
    env.reset(seed=0)
    peer = NumpyArmEnv(sc64.segment.plant, 64, env.arm.state(0))
    r_env = median_rate(env_rate(env), args.repeat)
    r_peer = median_rate(peer_rate(peer), args.repeat)
    print("single environment, N = 64, T = %g s, episodes of %d periods (medians of %d):" % (T, EPISODE, args.repeat))
    print("  hyperarm.ArmEnv.step        %10.0f steps/s  (plant + observer, Crank-Nicolson)" % r_env)
    print("  numpy explicit FD peer      %10.0f steps/s  (plant only, %d explicit step(s) per period)"
          % (r_peer, peer.m))
    print("  ratio hyperarm / numpy      %10.2f" % (r_env / r_peer))
    rod = ha.ArmEnv(sc64, observe="sensors", episode_steps=EPISODE, sample_period=T, plant="rod")
    print("  hyperarm.ArmEnv(plant='rod') %9.0f steps/s  (the planar rod, %d elements, and the observer; zero "
          "torque: the unstable rod falls and the episode restarts)"
          % (median_rate(env_rate(rod), args.repeat), sc64.segment.rod.elements))
    sc32 = ha.load_config(None, ["simulation.N=32"])
    print("VectorArmEnv, 256 arms, N = 32 (arm-steps per second):")
    for threads in (1, 2):
        vec = ha.VectorArmEnv(sc32, num_envs=256, threads=threads, episode_steps=EPISODE, sample_period=T)
        print("  threads = %d                 %10.0f arm-steps/s" % (vec.threads, median_rate(vector_rate(vec), args.repeat)))
    tau = torques(200)
    ref, _, _ = arm_tip(512, tau, dt=T / 64)
    scale = np.max(np.abs(ref))
    print("accuracy: the tip angle over 2 s under a held torque (tau_r + 0.5 sin 3t), against N = 512 with 64 "
          "steps per period (largest tip angle %.3g rad); the largest error:" % scale)
    for N in (32, 64):
        ours, _, _ = arm_tip(N, tau)
        fine_t, _, _ = arm_tip(N, tau, dt=T / 64)
        theirs, p = peer_tip(N, tau)
        print("  N = %3d  hyperarm step %.2e (in time %.2e, in space %.2e)   numpy peer %.2e (dt = %.3g s)"
              % (N, np.max(np.abs(ours - ref)), np.max(np.abs(ours - fine_t)), np.max(np.abs(fine_t - ref)),
                 np.max(np.abs(theirs - ref)), p.dt))


if __name__ == "__main__":
    main()
