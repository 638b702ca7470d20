# ADD-AUC evaluation (src/eval/metrics.py): virtual controllers off, nominal gravity and friction.
name: default
episodes: 20             # deterministic rollouts per checkpoint (paper: 20)
checkpoint: best         # best | last
tau_max: 0.10            # m, upper end of the ADD thresholds
thresholds: 101          # points of the stored success curve
target: null             # run directory or checkpoint to evaluate (the positional argument); null: run.dir
sweep_dir: null          # heatmap: folder searched for eval artifacts (the positional argument), or a list of
                         # folders (heatmap only; curves takes one); null: paths.outputs
figures_dir: null        # heatmap: where its figures and tables go; null: <sweep_dir>/figures, or
                         # <paths.outputs>/figures for a list of folders
grid: null               # heatmap: cells expected even if no run filled them ("not run"), e.g.
                         # {methods: [ours, objdex], hands: [allegro, schunk], clips: [lidbox-0-100]}
solve_marks: [2, 4, 8]   # curves: minutes at which the time-to-solve table reads ADD-AUC
solve_bar: 0.8           # curves: ADD-AUC counted as solved
startup_s: 0.0           # curves: s added to every run's wall time (a one-off kernel build the runs shared)
terms_gains: first       # terms: a policy's conditions: first (training's first epoch) | checkpoint (its saved curriculum)
squeeze: [0.0, 0.02, 0.04, 0.08]   # squeeze probe: m each wrist is pushed toward the object (one world each)
collect_to: null         # collect: the results folder runs are copied into (config, thinned log, eval summaries)
log_rows: 500            # collect: at most this many rows of a training log are kept (evaluated rows always)
index: results/index.yaml   # report: the index of the result sets it reports
report: docs/results.md     # report: the page it writes
readmes: null            # report: folder under which the results folders' README.md go (null: beside the index)
headline: README.md      # report: the README whose headline block it rewrites (null: none)
headline_out: null       # report: write that README elsewhere instead (null: in place)
