# §6.2's conjecture: at some map density the derivative-based methods become viable.  The square at
# the thesis's 0.1 m and 2, 4 and 8 times finer (config/maps/density/: up to 64 times the points),
# every scipy method, 3 replicates, the thesis's 500-cycle cap; the derivative-based methods take a
# finite-difference step of the map's point spacing (config/coverage.yaml optimizer/diff_step: null).
#   make campaign CAMPAIGN=campaigns/density.yaml
results: results/campaigns/density
seed: 2020
groups:
  - name: spacing-100mm
    kind: offline
    maps: [square]
    methods: [Powell, COBYLA, Nelder-Mead, CG, BFGS, Newton-CG, L-BFGS-B, TNC, SLSQP, trust-constr, dogleg,
              trust-ncg, trust-exact, trust-krylov]
    replicates: 3
  - name: spacing-50mm
    kind: offline
    maps: [config/maps/density/square_0.05.yaml]
    methods: [Powell, COBYLA, Nelder-Mead, CG, BFGS, Newton-CG, L-BFGS-B, TNC, SLSQP, trust-constr, dogleg,
              trust-ncg, trust-exact, trust-krylov]
    replicates: 3
  - name: spacing-25mm
    kind: offline
    maps: [config/maps/density/square_0.025.yaml]
    methods: [Powell, COBYLA, Nelder-Mead, CG, BFGS, Newton-CG, L-BFGS-B, TNC, SLSQP, trust-constr, dogleg,
              trust-ncg, trust-exact, trust-krylov]
    replicates: 3
  - name: spacing-12mm5
    kind: offline
    maps: [config/maps/density/square_0.0125.yaml]
    methods: [Powell, COBYLA, Nelder-Mead, CG, BFGS, Newton-CG, L-BFGS-B, TNC, SLSQP, trust-constr, dogleg,
              trust-ncg, trust-exact, trust-krylov]
    replicates: 3
