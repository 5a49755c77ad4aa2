"""The README's Python example: design, prove and simulate one unstable segment (run by CTest)."""
# readme begin
import hyperarm as ha

plant = ha.PlantCoefficients(a=1.0, b=-0.5, c=3.0, d=1.0, l=1.0)  # c > 0: unstable open loop
design = ha.design_observer(plant, ha.ObserverTarget(cbar=-2.0, theta=0.5))
proof = ha.error_system_spectrum(design, discretisation="collocation", N=32)
print(f"observer error abscissa {proof.spectral_abscissa:.6f} (target b/2 = -0.25)")

scenario = ha.load_config(None, ["controller.type=output_feedback", "reference.tip_angle=0.2"])
loop = ha.ClosedLoop(scenario.segment)
run = ha.simulate(loop, t_end=30.0)
print(f"tip angle {run.ql[-1]:.4f} rad at t = {run.t[-1]:.0f} s; status {run.status}")
# readme end
assert design.ok and proof.ok and run.ok
assert abs(proof.spectral_abscissa + 0.25) < 1e-9
assert abs(run.ql[-1] - 0.2) < 1e-2
