# Figure 2a at N = 2,000 on three piles per friction angle: is "more elongated with a
# larger friction angle" above the pile-to-pile noise? (docs/flyby_results.md, "N = 2,000,
# Fig. 2a on three piles"). The piles are the ejection map's (scripts/ejection_map.sh
# builds them); each point runs to convergence on one thread.
#   mpirun -n 2 build/tidalfrag sweep configs/sweep_fig2a_piles.yaml
#   /usr/bin/python3 scripts/flyby_study.py out/sweep_fig2a_piles/*/dem.h5
base: fig2a_phi35.yaml
output_dir: out/sweep_fig2a_piles
grid:
  flyby.material.preset: [phi27, phi32, phi35, phi38]
  inputs.aggregate: [out/ejection_piles/seed1/aggregate.h5, out/ejection_piles/seed2/aggregate.h5,
                     out/ejection_piles/seed3/aggregate.h5]
  threads: [1]
