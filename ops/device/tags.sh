# Names for a train.sh run from its per-run Hydra overrides (sourced by train.sh; ops/tests/test_device_scripts.py).
#   run_tag "<overrides>": the run.tag, each override's last key and its value ("a.b.early_task=0.5" ->
#     -early_task_0.5), empty for none. seed= makes no tag: the run directory already says seed<N>, and
#     seeds of one method must stay one method for the heatmap. Nor does rl.max_minutes=, a budget and no
#     variant: that run's own cap on its training minutes, summed over its calls (train.sh's <minutes> for
#     the others), so a run resumed from an earlier session trains beside new ones without renaming it.
#   log_tag <method> <clip> <hand> "<overrides>": the [tag] on the run's lines of the combined log.
run_tag() {
  local tagged
  tagged=$(echo "${1:-}" | tr ' ' '\n' | grep -v -e '^seed=' -e '^rl\.max_minutes=' -e '^$' | paste -sd' ')
  [ -z "$tagged" ] || echo "-$(echo "$tagged" | sed -E 's/(^| )[^ =]*\.([^. =]+=)/\1\2/g' | tr -c 'A-Za-z0-9.\n' '_')"
}
log_tag() {
  local seed
  seed=$(echo "${4:-}" | tr ' ' '\n' | sed -n 's/^seed=//p' | tail -n 1)
  echo "$1-$2-$3${seed:+-seed$seed}$(run_tag "${4:-}")"
}
