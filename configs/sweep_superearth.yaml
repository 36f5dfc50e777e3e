# The paper's second set at N = 2,000 on three piles: a 2e7 m super-Earth (the ejection
# map's 100 m piles scaled by 2e5 in length, same packing and density:
# scripts/scale_aggregate.py) past the 0.5 M_sun star at d_p = 4e8 m, e_0 = 0.999, to
# +12 h, with the Figure scenes' contact and gravity settings (5% overlap, gravity every
# 50 steps). docs/ejection.md, "The super-Earth set".
#   for s in 1 2 3; do /usr/bin/python3 scripts/scale_aggregate.py out/ejection_piles/seed$s/aggregate.h5 \
#       out/ejection_piles/seed${s}_R2e7/aggregate.h5 200000; done
#   mpirun -n 2 build/tidalfrag sweep configs/sweep_superearth.yaml
base: superearth.yaml
output_dir: out/sweep_superearth
grid:
  stages: [[flyby]]
  inputs.aggregate: [out/ejection_piles/seed1_R2e7/aggregate.h5, out/ejection_piles/seed2_R2e7/aggregate.h5,
                     out/ejection_piles/seed3_R2e7/aggregate.h5]
  threads: [1]
  flyby.end_time: [12 h]
  flyby.material.max_overlap_fraction: [0.05]
  flyby.integration.gravity_interval: [50]
  flyby.integration.skin_fraction: [0.25]
