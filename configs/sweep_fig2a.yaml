# Figure 2a: friction angle 27 .. 38 deg at d_p = 3.5e8 m, no cohesion.
base: fig2a_phi35.yaml
output_dir: out/sweep_fig2a
grid:
  flyby.material.preset: [phi27, phi32, phi35, phi38]
