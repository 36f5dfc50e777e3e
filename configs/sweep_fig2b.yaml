# Figure 2b: cohesion switched on 3 h after periastron (sintering), C = 0.8 / 2.1 / 5.2 Pa.
base: fig2b_C5.2.yaml
output_dir: out/sweep_fig2b
grid:
  flyby.sintering.cohesion_preset: [C0.8, C2.1, C5.2]
