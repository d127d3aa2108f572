# §6.2's conjecture: at some map density the derivative-based methods become viable.  The square at
# the thesis's 0.1 m and 2, 4 and 8 times finer (config/maps/density/: up to 64 times the points),
# the thesis's 500-cycle cap; the derivative-based methods take a finite-difference step of the
# map's point spacing (config/coverage.yaml optimizer/diff_step: null), and one group takes scipy's
# own step (~1.5e-8), the thesis's.
#   make campaign CAMPAIGN=campaigns/density.yaml
#
# Timed first, one run each on this 2-core machine (docs/reproduction.md): Powell 3 s at 10,000
# points, 11 s at 40,000, 72 s at 160,000, 402 s (1.6 GB) at 640,000; a Hessian method costs ~5x
# Powell (Newton-CG 47 s at 10,000, 259 s at 40,000).  Every method with 3 replicates at every
# density is ~40 worker-hours here, so the finer densities are cut: 3 replicates of every method at
# 0.1 m; 1 of every method at 0.05 m; 1 of the methods without a Hessian at 0.025 m; Powell and the
# two cheapest first-derivative methods, 1 each, at 0.0125 m.  ~2 worker-hours.
results: results/campaigns/density
seed: 2020
groups:
  - name: spacing-100mm
    kind: offline
    maps: [square]
    methods: [Powell, COBYLA, Nelder-Mead, CG, BFGS, Newton-CG, L-BFGS-B, TNC, SLSQP, trust-constr, dogleg,
              trust-ncg, trust-exact, trust-krylov]
    replicates: 3
  - name: scipy-step-100mm    # the thesis's: scipy's default step, where every gradient is zero
    kind: offline
    maps: [square]
    methods: [CG, BFGS, Newton-CG, L-BFGS-B, TNC, SLSQP, trust-constr, dogleg, trust-ncg, trust-exact, trust-krylov]
    replicates: 1
    config: {optimizer: {diff_step: 1.5e-8}}
  - name: spacing-50mm
    kind: offline
    maps: [config/maps/density/square_0.05.yaml]
    methods: [Powell, COBYLA, Nelder-Mead, CG, BFGS, Newton-CG, L-BFGS-B, TNC, SLSQP, trust-constr, dogleg,
              trust-ncg, trust-exact, trust-krylov]
    replicates: 1
  - name: spacing-25mm
    kind: offline
    maps: [config/maps/density/square_0.025.yaml]
    methods: [Powell, COBYLA, Nelder-Mead, CG, BFGS, L-BFGS-B, TNC, SLSQP]
    replicates: 1
  - name: spacing-12mm5
    kind: offline
    maps: [config/maps/density/square_0.0125.yaml]
    methods: [Powell, CG, BFGS]
    replicates: 1
